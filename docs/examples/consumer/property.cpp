// A RapidCheck property in a project that uses an installed revmesh: meshes drawn from
// <revmesh/rapidcheck.hpp> go through the oracle. Here the "operation" under test is the
// identity (before = after), which the oracle must accept; a real project would apply its
// own operation to `after`.
#include <rapidcheck.h>

#include <revmesh/oracle.hpp>
#include <revmesh/rapidcheck.hpp>

int main() {
  const bool ok = rc::check("identity is a valid operation", [](const revmesh::gen::TetMesh& m) {
    revmesh::oracle::PlainMesh before;
    before.dimension = 3;
    before.world = m.points;
    before.elements = m.cells;
    RC_ASSERT(revmesh::oracle::check_operation(before, before).ok);
  });
  return ok ? 0 : 1;
}
