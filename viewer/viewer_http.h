// sam_viewer's HTTP side (cpp-httplib): the page at /, and the JSON and PNG API the page polls
// and posts to (docs/VIEWER.md). No httplib types here.
#pragma once

#include <memory>
#include <string>

#include "viewer/viewer_session.h"

namespace sam::viewer {

class ViewerHttpServer {
 public:
  // Binds host:port now (port 0 = any free port); throws std::runtime_error when it cannot.
  ViewerHttpServer(ViewerSession& session, const std::string& host, int port);
  ~ViewerHttpServer();  // stops
  ViewerHttpServer(const ViewerHttpServer&) = delete;
  ViewerHttpServer& operator=(const ViewerHttpServer&) = delete;

  int port() const;
  // Serves until Stop() (from another thread or a signal handler's thread).
  void Serve();
  void Stop();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// The page (HTML, CSS and script in one), compiled in.
const std::string& ViewerPage();

}  // namespace sam::viewer
