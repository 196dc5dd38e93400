// The API's routes, listed once: Server registers them with cpp-httplib and
// Server::routes() (and so the OpenAPI check) is derived from the same table.
#pragma once

#include <httplib.h>

#include <string>
#include <vector>

#include "server/service.hpp"

namespace ftclab::server {

// Answers one request; `body` is the request body already read (POST).
using ApiHandler = void (*)(Service& s, const httplib::Request& req, const std::string& body, httplib::Response& res);

struct ApiRoute {
  RouteInfo info;  // method and OpenAPI path template
  ApiHandler handler;
};

const std::vector<ApiRoute>& api_routes();
// The results page's files (every GET that no API route takes).
ApiHandler static_file_handler();

}  // namespace ftclab::server
