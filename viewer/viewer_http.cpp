#include "viewer/viewer_http.h"

#include <httplib.h>

#include <stdexcept>

#include <spdlog/spdlog.h>

namespace sam::viewer {
namespace {

int HttpStatusOf(const std::exception& error) {
  if (dynamic_cast<const client::EnvClientError*>(&error)) return 502;  // the environment server said no
  if (const auto* own = dynamic_cast<const ViewerError*>(&error)) {
    if (own->code() == "INVALID_ARGUMENT") return 400;
    if (own->code() == "NOT_FOUND") return 404;
    if (own->code() == "FAILED_PRECONDITION") return 409;
  }
  return 500;
}

void SendJson(httplib::Response& response, const nlohmann::json& body, int status = 200) {
  response.status = status;
  response.set_header("Cache-Control", "no-store");
  response.set_content(body.dump(), "application/json");
}

void SendPng(httplib::Response& response, const std::vector<unsigned char>& png) {
  response.set_header("Cache-Control", "no-store");
  response.set_content(reinterpret_cast<const char*>(png.data()), png.size(), "image/png");
}

// Runs `handler`; any exception becomes {"error": {code, message[, rpc]}} with its HTTP status.
template <typename Handler>
httplib::Server::Handler Answer(Handler handler) {
  return [handler](const httplib::Request& request, httplib::Response& response) {
    try {
      handler(request, response);
    } catch (const nlohmann::json::exception& error) {
      SendJson(response,
               {{"error", {{"code", "INVALID_ARGUMENT"}, {"message", std::string("bad JSON: ") + error.what()}}}}, 400);
    } catch (const std::exception& error) {
      SendJson(response, {{"error", ErrorJson(error)}}, HttpStatusOf(error));
    }
  };
}

// A POST body must be JSON with Content-Type application/json: other web pages cannot send that
// to 127.0.0.1 without a CORS preflight, which this server never allows.
nlohmann::json JsonBody(const httplib::Request& request) {
  const std::string type = request.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0) {
    throw ViewerError("INVALID_ARGUMENT", "POST bodies are JSON with Content-Type: application/json");
  }
  return request.body.empty() ? nlohmann::json::object() : nlohmann::json::parse(request.body);
}

Steer SteerNamed(const std::string& name) {
  if (name == "left") return Steer::kLeft;
  if (name == "forward" || name == "up") return Steer::kForward;
  if (name == "right") return Steer::kRight;
  if (name == "back" || name == "down") return Steer::kBack;
  throw ViewerError("INVALID_ARGUMENT", "steer '" + name + "': left, forward, right or back");
}

}  // namespace

class ViewerHttpServer::Impl {
 public:
  ViewerSession& session;
  httplib::Server server;
  int port = 0;

  explicit Impl(ViewerSession& s) : session(s) {}

  void Routes() {
    server.Get("/", Answer([](const httplib::Request&, httplib::Response& response) {
                 response.set_content(ViewerPage(), "text/html; charset=utf-8");
               }));
    server.Get("/api/state", Answer([this](const httplib::Request&, httplib::Response& response) {
                 SendJson(response, session.State());
               }));
    server.Get(R"(/api/channel/(\d+)\.png)",
               Answer([this](const httplib::Request& request, httplib::Response& response) {
                 SendPng(response, session.ChannelPng(std::stoi(request.matches[1].str())));
               }));
    server.Get("/api/scene.png", Answer([this](const httplib::Request&, httplib::Response& response) {
                 SendPng(response, session.ScenePng());
               }));
    server.Get("/api/qmap.png", Answer([this](const httplib::Request&, httplib::Response& response) {
                 SendPng(response, session.QMapPng());
               }));
    server.Get("/api/camera.png", Answer([this](const httplib::Request&, httplib::Response& response) {
                 const std::string png = session.CameraPng();
                 if (png.empty())
                   throw ViewerError("NOT_FOUND", "the server sends no camera view (only a robot bridge does)");
                 response.set_header("Cache-Control", "no-store");
                 response.set_content(png, "image/png");
               }));
    server.Post("/api/step", Answer([this](const httplib::Request& request, httplib::Response& response) {
                  const nlohmann::json body = JsonBody(request);
                  if (body.contains("pixel")) {
                    const auto& pixel = body.at("pixel");
                    if (!pixel.is_array() || pixel.size() != 2)
                      throw ViewerError("INVALID_ARGUMENT", "pixel is [row, col]");
                    SendJson(response, session.StepPixel(pixel.at(0).get<int>(), pixel.at(1).get<int>()));
                  } else if (body.contains("action")) {
                    SendJson(response, session.Step(body.at("action").get<int>()));
                  } else if (body.value("greedy", false)) {
                    SendJson(response, session.StepGreedy());
                  } else if (body.contains("steer")) {
                    SendJson(response, session.StepSteer(SteerNamed(body.at("steer").get<std::string>())));
                  } else {
                    throw ViewerError(
                        "INVALID_ARGUMENT",
                        R"(step with {"action": N}, {"pixel": [row, col]}, {"greedy": true} or {"steer": "left"})");
                  }
                }));
    server.Post("/api/reset", Answer([this](const httplib::Request& request, httplib::Response& response) {
                  const nlohmann::json body = JsonBody(request);
                  std::optional<std::uint64_t> seed;
                  if (body.contains("seed") && !body.at("seed").is_null()) seed = body.at("seed").get<std::uint64_t>();
                  SendJson(response, session.Reset(seed));
                }));
    server.Post("/api/run", Answer([this](const httplib::Request& request, httplib::Response& response) {
                  session.SetRunning(JsonBody(request).at("on").get<bool>());
                  SendJson(response, session.State());
                }));
  }
};

ViewerHttpServer::ViewerHttpServer(ViewerSession& session, const std::string& host, int port)
    : impl_(std::make_unique<Impl>(session)) {
  impl_->Routes();
  if (port == 0) {
    impl_->port = impl_->server.bind_to_any_port(host);
  } else if (impl_->server.bind_to_port(host, port)) {
    impl_->port = port;
  }
  if (impl_->port <= 0) throw std::runtime_error("sam_viewer: cannot listen on " + host + ":" + std::to_string(port));
}

ViewerHttpServer::~ViewerHttpServer() { Stop(); }

int ViewerHttpServer::port() const { return impl_->port; }

void ViewerHttpServer::Serve() { impl_->server.listen_after_bind(); }

void ViewerHttpServer::Stop() { impl_->server.stop(); }

}  // namespace sam::viewer
