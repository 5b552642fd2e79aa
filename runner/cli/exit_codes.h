#pragma once
// Exit codes are part of the public interface (shared/docs/interface.md).
namespace stancesweep::cli {
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitTasksFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 3;
}  // namespace stancesweep::cli
