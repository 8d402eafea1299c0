#include "reference/replay/trace.hpp"

#include <nettle/sha2.h>

#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace revmesh {

namespace {
template <int D>
nlohmann::ordered_json point_json(const Point<D>& p) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (double x : p) a.push_back(x);
  return a;
}
template <int D>
nlohmann::ordered_json vertex_json(const Mesh<D>& m, VId v) {
  return {
      {"id", v}, {"world", point_json<D>(m.world(v))}, {"material", point_json<D>(m.material(v))}};
}

// Little-endian bytes of a 64-bit value.
void put_le(std::string& out, std::uint64_t u) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>((u >> (8 * i)) & 0xff);
}
void put_double(std::string& out, double x) {
  if (x == 0) x = 0.0;  // -0 and +0 are the same coordinate for every predicate
  put_le(out, std::bit_cast<std::uint64_t>(x));
}

std::string sha256_hex(const std::string& bytes) {
  // Nettle's SHA-256: a small library (libcrypto, which did this before, added 1.3 MB to
  // the resident size of every process for this one digest).
  sha256_ctx ctx;
  sha256_init(&ctx);
  sha256_update(&ctx, bytes.size(), reinterpret_cast<const std::uint8_t*>(bytes.data()));
  std::uint8_t md[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, SHA256_DIGEST_SIZE, md);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (std::uint8_t b : md) {
    out += hex[b >> 4];
    out += hex[b & 15];
  }
  return out;
}
}  // namespace

template <int D>
std::string trace_line(const char* op, const Footprint<D>& fp, const Mesh<D>& m) {
  // nlohmann::ordered_json keeps the documented key order; doubles print in shortest
  // round-trip form.
  nlohmann::ordered_json j;
  j["op"] = op;
  j["remove"] = nlohmann::ordered_json::array();
  for (const auto& s : fp.removed) j["remove"].push_back(std::vector<VId>(s.begin(), s.end()));
  j["add"] = nlohmann::ordered_json::array();
  for (const auto& s : fp.added) j["add"].push_back(std::vector<VId>(s.begin(), s.end()));
  if (!fp.new_vertices.empty()) {
    j["new_vertices"] = nlohmann::ordered_json::array();
    for (VId v : fp.new_vertices) j["new_vertices"].push_back(vertex_json(m, v));
  }
  if (!fp.moved.empty()) {
    j["moved"] = nlohmann::ordered_json::array();
    for (VId v : fp.moved) j["moved"].push_back(vertex_json(m, v));
  }
  return j.dump();
}

template <int D>
TraceStart trace_start(const Mesh<D>& m) {
  const std::size_t n = m.vertex_slots(), e = m.element_slots();
  std::string bytes = "revmesh-start 1 " + std::to_string(D) + " " + std::to_string(n) + " " +
                      std::to_string(e) + "\n";
  bytes.reserve(bytes.size() + 16 * D * n + 8 * (D + 1) * e);
  for (Space sp : {Space::world, Space::material})
    for (std::size_t v = 0; v < n; ++v)
      for (double x : m.position(sp, static_cast<VId>(v))) put_double(bytes, x);
  for (std::size_t k = 0; k < e; ++k)
    for (VId v : m.element(static_cast<EId>(k)))
      put_le(bytes, static_cast<std::uint64_t>(static_cast<std::int64_t>(v)));
  return {static_cast<long long>(n), static_cast<long long>(e), sha256_hex(bytes)};
}

std::string trace_header(const TraceStart& s) {
  nlohmann::ordered_json j;
  j["revmesh_trace"] = 1;
  j["start"] = {{"vertices", s.vertices}, {"elements", s.elements}, {"sha256", s.sha256}};
  return j.dump();
}

template std::string trace_line<2>(const char*, const Footprint<2>&, const Mesh<2>&);
template std::string trace_line<3>(const char*, const Footprint<3>&, const Mesh<3>&);
template TraceStart trace_start<2>(const Mesh<2>&);
template TraceStart trace_start<3>(const Mesh<3>&);

}  // namespace revmesh
