#include "revisit/viz/html_page.h"

#include <nlohmann/json.hpp>

#include "revisit/core/error.h"

namespace revisit::viz {
namespace {

// The page's data element, empty in the template; viz/make-page.js fills the same one.
const std::string data_marker = R"(<script type="application/json" id="revisit-data">null</script>)";

/// JSON that can sit inside a <script> element: outside strings JSON has no "<", and inside
/// them \u003c is the same character, so no "</script>" can end the element early.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size() + json.size() / 64);
  for (const char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

}  // namespace

bool viewer_available() { return detail::page_template != nullptr; }

std::string viewer_missing_reason() {
  return viewer_available() ? std::string() : std::string(detail::missing_reason);
}

std::string html_page(const std::string& title, const std::vector<LayerFile>& files) {
  if (!viewer_available()) throw Error(viewer_missing_reason());
  std::string page = detail::page_template;
  const auto at = page.find(data_marker);
  if (at == std::string::npos || page.find(data_marker, at + 1) != std::string::npos)
    throw Error(
        "viewer page template: its data element is missing or repeated; this is a bug in viz/make-page.js");
  // The layers go in as they were written (already JSON), inside a small envelope built here
  // so that the title and the names are escaped.
  std::string data = R"({"title":)" + nlohmann::json(title).dump() + R"(,"files":[)";
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (files[i].geojson.empty())
      throw Error(files[i].name + ": empty layer text; this is a bug in the caller");
    data += (i ? "," : "") + std::string(R"({"name":)") + nlohmann::json(files[i].name).dump() +
            R"(,"collection":)" + files[i].geojson + "}";
  }
  data += "]}";
  page.replace(at, data_marker.size(),
               R"(<script type="application/json" id="revisit-data">)" + script_safe(data) + "</script>");
  return page;
}

}  // namespace revisit::viz
