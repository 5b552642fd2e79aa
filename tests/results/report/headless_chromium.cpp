#include "tests/results/report/headless_chromium.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <stdexcept>
#include <thread>

namespace stancesweep::test {

namespace {

using nlohmann::json;

// Flags for a closed network: without the networking switches Chromium keeps
// trying to reach its services and logs the failures.
std::vector<std::string> browser_arguments(const std::string& profile) {
  return {"/usr/bin/chromium",
          "--headless",
          "--no-sandbox",
          "--disable-gpu",
          "--disable-quic",
          "--no-first-run",
          "--disable-background-networking",
          "--disable-component-update",
          "--disable-sync",
          "--hide-scrollbars",
          "--mute-audio",
          "--user-data-dir=" + profile,
          "--remote-debugging-pipe",
          "about:blank"};
}

// In the forked child: the pipe ends become fds 3 (commands in) and 4
// (responses out), output goes to a log file, then the browser replaces us.
[[noreturn]] void exec_browser(int commands_fd, int responses_fd, const char* log_path, std::vector<char*>& argv) {
  int commands = fcntl(commands_fd, F_DUPFD, 10), responses = fcntl(responses_fd, F_DUPFD, 10);
  int log = open(log_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (commands < 0 || responses < 0 || log < 0 || dup2(commands, 3) < 0 || dup2(responses, 4) < 0 || dup2(log, 1) < 0 || dup2(log, 2) < 0)
    _exit(126);
  execv(argv[0], argv.data());
  _exit(127);
}

std::string describe_console_call(const json& params) {
  std::string text;
  for (const json& arg : params.value("args", json::array())) text += (text.empty() ? "" : " ") + arg.value("value", json("")).dump();
  return text;
}

}  // namespace

HeadlessChromium::HeadlessChromium(const std::string& work_folder) {
  std::array<int, 2> commands{}, responses{};
  if (pipe2(commands.data(), O_CLOEXEC) != 0 || pipe2(responses.data(), O_CLOEXEC) != 0) throw std::runtime_error("cannot create pipes");
  std::vector<std::string> args = browser_arguments(work_folder + "/chromium-profile");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::string log = work_folder + "/chromium.log";
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("cannot fork");
  if (pid_ == 0) exec_browser(commands[0], responses[1], log.c_str(), argv);
  close(commands[0]);
  close(responses[1]);
  to_browser_ = commands[1];
  from_browser_ = responses[0];
}

HeadlessChromium::~HeadlessChromium() {
  try {
    send({{"id", next_id_++}, {"method", "Browser.close"}});
  } catch (const std::exception&) {
    // Already gone: nothing to close.
  }
  close(to_browser_);
  close(from_browser_);
  // Closing the pipe ends the browser too; give it time, then make sure.
  for (int i = 0; i < 100; ++i) {
    if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
}

void HeadlessChromium::send(const json& message) {
  std::string bytes = message.dump();
  bytes.push_back('\0');
  for (std::size_t sent = 0; sent < bytes.size();) {
    ssize_t n = write(to_browser_, bytes.data() + sent, bytes.size() - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error("the browser closed its command pipe");
    sent += static_cast<std::size_t>(n);
  }
}

json HeadlessChromium::receive() {
  auto deadline = std::chrono::steady_clock::now() + timeout_;
  std::size_t end;
  while ((end = pending_.find('\0')) == std::string::npos) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    pollfd readable{from_browser_, POLLIN, 0};
    if (left <= 0 || poll(&readable, 1, static_cast<int>(left)) == 0) throw std::runtime_error("the browser did not answer in time");
    char buffer[65536];
    ssize_t n = read(from_browser_, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("the browser closed its response pipe (see chromium.log)");
    pending_.append(buffer, static_cast<std::size_t>(n));
  }
  json message = json::parse(pending_.substr(0, end));
  pending_.erase(0, end + 1);
  return message;
}

json HeadlessChromium::call(const std::string& method, const json& params) {
  int id = next_id_++;
  json message = {{"id", id}, {"method", method}, {"params", params}};
  if (!session_.empty()) message["sessionId"] = session_;
  send(message);
  for (;;) {
    json reply = receive();
    if (reply.value("id", 0) != id) {
      events_.push_back(std::move(reply));
      continue;
    }
    if (reply.contains("error")) throw std::runtime_error(method + ": " + reply["error"].dump());
    return reply["result"];
  }
}

void HeadlessChromium::wait_for_event(const std::string& method) {
  for (const json& e : events_)
    if (e.value("method", "") == method) return;
  for (;;) {
    events_.push_back(receive());
    if (events_.back().value("method", "") == method) return;
  }
}

void HeadlessChromium::open(const std::string& url, int width_px, int height_px) {
  session_.clear();
  std::string target = call("Target.createTarget", {{"url", "about:blank"}})["targetId"];
  session_ = call("Target.attachToTarget", {{"targetId", target}, {"flatten", true}})["sessionId"];
  for (const char* domain : {"Page.enable", "Runtime.enable", "Log.enable", "Network.enable"}) call(domain);
  call("Emulation.setDeviceMetricsOverride", {{"width", width_px}, {"height", height_px}, {"deviceScaleFactor", 1}, {"mobile", false}});
  events_.clear();
  call("Page.navigate", {{"url", url}});
  wait_for_event("Page.loadEventFired");
}

json HeadlessChromium::evaluate(const std::string& expression) {
  json result = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}});
  if (result.contains("exceptionDetails")) throw std::runtime_error("evaluate: " + result["exceptionDetails"].dump());
  return result["result"].value("value", json());
}

std::string HeadlessChromium::screenshot_png() {
  json size = call("Page.getLayoutMetrics")["cssContentSize"];
  json clip = {{"x", 0}, {"y", 0}, {"width", size["width"]}, {"height", size["height"]}, {"scale", 1}};
  return decode_base64(call("Page.captureScreenshot", {{"format", "png"}, {"captureBeyondViewport", true}, {"clip", clip}})["data"]);
}

std::vector<std::string> HeadlessChromium::problems() const {
  std::vector<std::string> found;
  for (const json& e : events_) {
    std::string method = e.value("method", "");
    const json& p = e.value("params", json::object());
    if (method == "Runtime.consoleAPICalled" && p.value("type", "") != "log" && p.value("type", "") != "info" &&
        p.value("type", "") != "debug")
      found.push_back("console " + p.value("type", "") + ": " + describe_console_call(p));
    else if (method == "Runtime.exceptionThrown") found.push_back("exception: " + p["exceptionDetails"].dump());
    else if (method == "Log.entryAdded" && (p["entry"].value("level", "") == "error" || p["entry"].value("level", "") == "warning"))
      found.push_back("log " + p["entry"].value("level", "") + ": " + p["entry"].value("text", ""));
    else if (method == "Network.loadingFailed") found.push_back("load failed: " + p.value("errorText", ""));
  }
  return found;
}

std::vector<std::string> HeadlessChromium::requested_urls() const {
  std::vector<std::string> urls;
  for (const json& e : events_)
    if (e.value("method", "") == "Network.requestWillBeSent") urls.push_back(e["params"]["request"].value("url", ""));
  return urls;
}

std::string decode_base64(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;  // padding (or anything else) ends the data
  };
  std::string bytes;
  unsigned bits = 0;
  int bit_count = 0;
  for (char c : text) {
    int v = value(c);
    if (v < 0) break;
    bits = (bits << 6) | static_cast<unsigned>(v);
    bit_count += 6;
    if (bit_count >= 8) {
      bit_count -= 8;
      bytes.push_back(static_cast<char>((bits >> bit_count) & 0xFF));
    }
  }
  return bytes;
}

}  // namespace stancesweep::test
