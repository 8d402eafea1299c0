// The viewer page of a build configured with -DREVMESH_VIEWER=OFF (no Node.js): empty,
// and `revmesh view` says so (reference/cli/view.hpp).
#include <string_view>

namespace revmesh::viewer_page {
std::string_view head() {
  return {};
}
std::string_view tail() {
  return {};
}
bool available() {
  return false;
}
}  // namespace revmesh::viewer_page
