// The page's files, compiled into mwd-web (web/assets/, made into
// embedded_assets.cpp at build time): nothing is read from disk.
#pragma once

#include <span>
#include <string_view>

namespace mwd::web {

struct EmbeddedAsset {
  std::string_view path;  // "/app.js"; "/" is index.html
  std::string_view content_type;
  std::string_view body;
};

std::span<const EmbeddedAsset> embedded_assets() noexcept;
const EmbeddedAsset* find_asset(std::string_view path) noexcept;

}  // namespace mwd::web
