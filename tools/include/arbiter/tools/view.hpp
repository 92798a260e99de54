#pragma once
// What `arbiter drive --live` shares with `arbiter view` (tools/src/view_command.cpp,
// tools/src/view_live.cpp; docs/viewer.md): the page of a drive trace, and a small HTTP server
// on 127.0.0.1 that serves the page of a running drive and streams its new tick lines to it as
// Server-Sent Events.

#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace arbiter::tools {

/// The page script bundled at build time ($ARBITER_VIEW_BUNDLE, else share/arbiter/view/viewer.js
/// beside the executable's bin/).
std::filesystem::path viewBundlePath();

/// The self-contained page of a drive trace given as its text (`file` names it in messages and
/// anchors a relative map path). `live`: the page also follows `events` on its server.
/// Throws std::runtime_error for bad input (the file, the line and what is wrong).
std::string drivePage(const std::filesystem::path& file, const std::string& text, bool live);

/// Serves a running drive on 127.0.0.1:port: `/` is the page of the lines pushed so far (once the
/// header and a first tick are in), `/events?from=N` streams the tick lines from the N-th on,
/// one Server-Sent Event each, then an `end` event once end() was called. Each connection is
/// served by its own thread; nothing listens on other interfaces.
class LiveServer {
 public:
  /// Throws std::runtime_error when it cannot listen on the port.
  LiveServer(int port, std::filesystem::path traceFile);
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  /// A trace line (the header first, then the ticks).
  void push(const std::string& line);
  /// The drive ended: the streams send `end` and close.
  void end();

  struct State {
    std::mutex mutex;
    std::condition_variable changed;
    std::vector<std::string> lines;
    bool ended = false;
    std::filesystem::path traceFile;
  };

 private:
  std::shared_ptr<State> state_;
  int listener_ = -1;
  std::thread acceptor_;
};

}  // namespace arbiter::tools
