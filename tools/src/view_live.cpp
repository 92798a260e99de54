// The server of `arbiter drive --live PORT` (tools/include/arbiter/tools/view.hpp): the page of
// the running drive at "/", its new tick lines as Server-Sent Events at "/events?from=N".
// Plain POSIX sockets on 127.0.0.1, one thread per connection.

#if defined(ARBITER_HAVE_VERIFICATION) && defined(ARBITER_HAVE_GEOMETRY)

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <string_view>

#include "arbiter/tools/view.hpp"

namespace arbiter::tools {

namespace {

/// Sends all of `text`; false when the client went away (no SIGPIPE: MSG_NOSIGNAL).
bool sendAll(int socket, std::string_view text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    const auto n = ::send(socket, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

std::string response(std::string_view status, std::string_view type, const std::string& body) {
  return "HTTP/1.1 " + std::string(status) + "\r\nContent-Type: " + std::string(type) +
         "\r\nContent-Length: " + std::to_string(body.size()) + "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n" + body;
}

/// The page of the lines so far, once the header and a first tick are in (or the drive ended).
void servePage(int client, LiveServer::State& state) {
  std::string text;
  {
    std::unique_lock lock(state.mutex);
    state.changed.wait(lock, [&] { return state.lines.size() >= 2 || state.ended; });
    for (const auto& l : state.lines) text += l + '\n';
  }
  try {
    sendAll(client, response("200 OK", "text/html; charset=utf-8", drivePage(state.traceFile, text, true)));
  } catch (const std::exception& e) {
    sendAll(client, response("500 Internal Server Error", "text/plain; charset=utf-8", std::string(e.what()) + '\n'));
  }
}

/// Tick lines from the from-th on (0: the first tick), then "end".
void serveEvents(int client, LiveServer::State& state, std::size_t from) {
  if (!sendAll(client, "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
                       "Connection: keep-alive\r\n\r\n")) {
    return;
  }
  std::size_t next = from + 1;  // line 0 is the header
  for (;;) {
    std::vector<std::string> batch;
    bool ended = false;
    {
      std::unique_lock lock(state.mutex);
      state.changed.wait(lock, [&] { return state.lines.size() > next || state.ended; });
      for (; next < state.lines.size(); ++next) batch.push_back(state.lines[next]);
      ended = state.ended;
    }
    std::string chunk;
    for (const auto& l : batch) chunk += "data: " + l + "\n\n";
    if (ended) chunk += "event: end\ndata: the drive ended\n\n";
    if (!sendAll(client, chunk) || ended) return;
  }
}

void serveClient(int client, const std::shared_ptr<LiveServer::State>& state) {
  char buffer[4096];
  const auto n = ::read(client, buffer, sizeof buffer - 1);
  const std::string request(buffer, n > 0 ? static_cast<std::size_t>(n) : 0U);
  const auto pathStart = request.find(' ');
  const auto pathEnd = pathStart == std::string::npos ? pathStart : request.find(' ', pathStart + 1);
  const std::string target = pathEnd == std::string::npos ? "" : request.substr(pathStart + 1, pathEnd - pathStart - 1);
  const std::string path = target.substr(0, target.find('?'));
  if (request.rfind("GET ", 0) != 0) {
    sendAll(client, response("405 Method Not Allowed", "text/plain", ""));
  } else if (path == "/" || path == "/view.html") {
    servePage(client, *state);
  } else if (path == "/events") {
    std::size_t from = 0;
    if (const auto q = target.find("from="); q != std::string::npos) {
      const char* begin = target.data() + q + 5;
      std::from_chars(begin, target.data() + target.size(), from);  // not a number: from the start
    }
    serveEvents(client, *state, from);
  } else {
    sendAll(client, response("404 Not Found", "text/plain", ""));
  }
  ::close(client);
}

}  // namespace

LiveServer::LiveServer(int port, std::filesystem::path traceFile) : state_(std::make_shared<State>()) {
  state_->traceFile = std::move(traceFile);
  listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener_ < 0) throw std::runtime_error("cannot open a socket");
  const int yes = 1;
  ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // localhost only
  if (::bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 || ::listen(listener_, 16) != 0) {
    ::close(listener_);
    throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(port) + " (in use?)");
  }
  acceptor_ = std::thread([listener = listener_, state = state_] {
    for (;;) {
      const int client = ::accept(listener, nullptr, nullptr);
      if (client < 0) return;  // the listener was shut down
      std::thread(serveClient, client, state).detach();
    }
  });
}

LiveServer::~LiveServer() {
  end();
  ::shutdown(listener_, SHUT_RDWR);
  ::close(listener_);
  if (acceptor_.joinable()) acceptor_.join();
}

void LiveServer::push(const std::string& line) {
  {
    const std::lock_guard lock(state_->mutex);
    state_->lines.push_back(line);
  }
  state_->changed.notify_all();
}

void LiveServer::end() {
  {
    const std::lock_guard lock(state_->mutex);
    state_->ended = true;
  }
  state_->changed.notify_all();
}

}  // namespace arbiter::tools

#endif
