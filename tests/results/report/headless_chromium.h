#pragma once
// A real headless Chromium (Debian's /usr/bin/chromium) driven over the Chrome
// DevTools Protocol on --remote-debugging-pipe: the browser reads
// NUL-terminated JSON messages on fd 3 and writes them on fd 4, so no port,
// no WebSocket and no network is involved. Every page problem the protocol
// reports is collected: console errors and warnings, uncaught exceptions, log
// entries (CSP violations, failed loads) and every URL the page requested.
#include <sys/types.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stancesweep::test {

class HeadlessChromium {
 public:
  // Starts the browser with a new empty profile under `work_folder`.
  explicit HeadlessChromium(const std::string& work_folder);
  ~HeadlessChromium();
  HeadlessChromium(const HeadlessChromium&) = delete;
  HeadlessChromium& operator=(const HeadlessChromium&) = delete;

  // Opens `url` in a new tab of `width_px` x `height_px` and waits for its load event.
  void open(const std::string& url, int width_px, int height_px);
  // Runtime.evaluate with returnByValue: the expression's JSON-able value.
  nlohmann::json evaluate(const std::string& expression);
  // PNG bytes of the whole page (beyond the viewport), at one pixel per CSS px.
  std::string screenshot_png();

  // "console error: ...", "exception: ...", "log error: ...", "load failed: ..."
  std::vector<std::string> problems() const;
  std::vector<std::string> requested_urls() const;

 private:
  nlohmann::json call(const std::string& method, const nlohmann::json& params = nlohmann::json::object());
  void send(const nlohmann::json& message);
  nlohmann::json receive();  // the next message; std::runtime_error on timeout or a closed pipe
  void wait_for_event(const std::string& method);

  pid_t pid_ = -1;
  int to_browser_ = -1, from_browser_ = -1;
  std::string pending_;  // bytes read past the last message
  int next_id_ = 1;
  std::string session_;  // the tab's flat session id
  std::vector<nlohmann::json> events_;
  std::chrono::seconds timeout_{60};
};

// Standard base64 (RFC 4648), as the protocol sends binary data.
std::string decode_base64(const std::string& text);

}  // namespace stancesweep::test
