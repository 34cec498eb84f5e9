#pragma once
/// Node orderings of a membrane mesh for the force assembly: the order the nodes are
/// numbered in decides how scattered the gathers of a triangle's three nodes and a
/// node's incident triangles are in memory. METIS's nested-dissection ordering
/// (METIS_NodeND on the node graph) numbers neighbours close together; `capflow bench
/// --scene` times the assembly in both orders (docs/performance.md).

#include "capflow/membrane/mesh.hpp"

#include <vector>

namespace capflow::membrane {

/// True when this build has METIS.
bool metis_available();

/// new_index[old] from METIS_NodeND; throws if the build has no METIS.
std::vector<int> metis_node_order(const TriangleMesh& mesh);

/// The mesh with nodes renumbered by new_index and triangles sorted by their smallest
/// new node index (their orientation kept).
TriangleMesh reorder_nodes(const TriangleMesh& mesh, const std::vector<int>& new_index);

} // namespace capflow::membrane
