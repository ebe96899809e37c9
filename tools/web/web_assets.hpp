#pragma once
/// \file web_assets.hpp
/// The page's files (tools/web/www/), compiled into the binary by embed_assets.cmake so that
/// raymcl-web runs from build/bin with nothing beside it and the page needs no network.
#include <string_view>
#include <vector>

namespace raymcl::web {

struct WebAsset {
  std::string_view path;          ///< URL path, e.g. "/app.js".
  std::string_view content_type;  ///< e.g. "text/javascript; charset=utf-8".
  std::string_view body;          ///< The file's bytes.
};

/// Every embedded file (generated at build time).
const std::vector<WebAsset>& web_assets();

/// The file served at `path` ("/" is "/index.html"), or nullptr. Exact matches only: no file
/// system is involved, so no path can reach outside the page's files.
const WebAsset* find_web_asset(std::string_view path);

}  // namespace raymcl::web
