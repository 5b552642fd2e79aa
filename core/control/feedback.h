#pragma once
// Delayed sensorimotor feedback laws: how a muscle's excitation follows from
// its optimised activation and delayed sensory signals. Pure functions; the
// delays themselves are core/control/delay.h.
namespace stancesweep::control {

enum class ControlKind {
  None,           // activations held at their optimised values (no activation dynamics)
  StretchReflex,  // each muscle from its own delayed fibre stretch and stretch velocity
};

struct FeedbackSettings {
  ControlKind kind = ControlKind::None;
  double delay_s = 0.1;
  // Stretch reflex (excitation per unit of the normalised signal):
  double length_gain = 0.0;    // per optimal fibre length of stretch beyond the initial fibre length
  double velocity_gain = 0.0;  // per optimal fibre length per second of lengthening (s)

  bool on() const { return kind != ControlKind::None; }
  bool operator==(const FeedbackSettings&) const = default;
};

// Stretch reflex: u = clamp(a0 + kl [l~(t-d) - l~0]+ + kv [v~(t-d) - v~0]+, 0, 1),
// l~ the fibre length over the optimal fibre length, v~ its rate (1/s, positive
// lengthening), both from their values at the start (l~0, v~0; v~0 is zero but
// for numerical residue), [x]+ = max(x, 0): only stretch excites.
double stretch_reflex_excitation(const FeedbackSettings& s, double optimised_activation, double delayed_stretch,
                                 double delayed_stretch_rate_per_s);

}  // namespace stancesweep::control
