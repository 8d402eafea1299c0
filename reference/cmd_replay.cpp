// revmesh replay --mesh FILE --trace FILE [--reverse] [--json]: validates a trace of
// operations line by line (reference/replay.hpp). Exit 0 every line valid (and, with
// --reverse, the start restored bit-for-bit), 1 a line failed, 2 unreadable input.
#include <iostream>
#include <nlohmann/json.hpp>

#include "reference/commands.hpp"
#include "reference/replay.hpp"

namespace revmesh {

namespace {

nlohmann::ordered_json line_json(const ReplayLine& r) {
  nlohmann::ordered_json j;
  j["line"] = r.line;
  j["op"] = r.op;
  j["ok"] = r.ok;
  if (!r.invariant.empty()) j["invariant"] = r.invariant;
  if (!r.kind.empty()) j["kind"] = r.kind;
  if (!r.elements.empty()) j["elements"] = r.elements;
  if (!r.vertices.empty()) j["vertices"] = r.vertices;
  if (!r.message.empty()) j["message"] = r.message;
  if (!r.all.empty()) j["violations"] = r.all;
  return j;
}

void print_json(const ReplayArgs& a, const ReplayReport& rep) {
  nlohmann::ordered_json j;
  j["mesh"] = a.mesh;
  j["trace"] = a.trace;
  j["dimension"] = rep.dimension;
  j["lines"] = rep.lines_read;
  j["valid"] = rep.ok();
  j["exit_code"] = rep.exit_code();
  j["first_failure"] = rep.failure() ? line_json(*rep.failure()) : nlohmann::ordered_json();
  j["notes"] = nlohmann::ordered_json::array();
  for (const auto& r : rep.results)
    if (r.ok && !r.kind.empty()) j["notes"].push_back(line_json(r));
  if (rep.reversed) {
    j["restored"] = rep.restored;
    if (!rep.restored) j["restore_difference"] = rep.restore_difference;
  }
  std::cout << j.dump(2) << "\n";
}

// TRACE:LINE: INVARIANT KIND: MESSAGE (the format compilers use for file positions).
void print_text(const ReplayArgs& a, const ReplayReport& rep) {
  std::size_t notes = 0;
  for (const auto& r : rep.results)
    if (r.ok && !r.kind.empty()) {
      ++notes;
      std::cout << a.trace << ":" << r.line << ": note: " << r.kind << ": " << r.message << "\n";
    }
  if (const ReplayLine* f = rep.failure()) {
    const std::string where = rep.start_invalid ? a.mesh : a.trace + ":" + std::to_string(f->line);
    const std::string label = f->invariant == f->kind ? f->kind : f->invariant + " " + f->kind;
    const std::string text = where + ": " + label + ": " + f->message;
    if (rep.unreadable()) {
      print_error(f->line ? text : f->message);
    } else {
      std::cout << text << "\n";
      for (std::size_t k = 1; k < f->all.size(); ++k) std::cout << "  also: " << f->all[k] << "\n";
    }
  } else {
    std::cout << a.trace << ": " << rep.results.size() << " operations valid";
    if (notes) std::cout << " (" << notes << " notes)";
    std::cout << "\n";
  }
  if (rep.reversed && !rep.unreadable())
    std::cout << (rep.restored ? "reverse: the starting mesh is restored bit-for-bit\n"
                               : "reverse: NOT restored: " + rep.restore_difference + "\n");
}

}  // namespace

int cmd_replay(const ReplayArgs& a) {
  ReplayOptions opt;
  opt.reverse = a.reverse;
  const ReplayReport rep = replay_files(a.mesh, a.trace, opt);
  a.json ? print_json(a, rep) : print_text(a, rep);
  return rep.exit_code();
}

}  // namespace revmesh
