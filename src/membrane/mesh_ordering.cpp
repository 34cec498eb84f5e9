#include "capflow/membrane/mesh_ordering.hpp"

#include "capflow/core/error.hpp"

#include <algorithm>
#include <set>

#if defined(CAPFLOW_USE_METIS)
#include <metis.h>
#endif

namespace capflow::membrane {

bool metis_available()
{
#if defined(CAPFLOW_USE_METIS)
    return true;
#else
    return false;
#endif
}

std::vector<int> metis_node_order(const TriangleMesh& mesh)
{
#if defined(CAPFLOW_USE_METIS)
    // The node graph (edges of the triangles) in METIS's compressed rows.
    std::vector<std::set<int>> neighbours(mesh.nodes.size());
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            neighbours[t[k]].insert(t[(k + 1) % 3]);
            neighbours[t[(k + 1) % 3]].insert(t[k]);
        }
    std::vector<idx_t> xadj{0}, adjncy;
    for (const auto& list : neighbours) {
        adjncy.insert(adjncy.end(), list.begin(), list.end());
        xadj.push_back(static_cast<idx_t>(adjncy.size()));
    }
    idx_t n = static_cast<idx_t>(mesh.nodes.size());
    std::vector<idx_t> perm(mesh.nodes.size()), iperm(mesh.nodes.size());
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_NUMBERING] = 0;
    if (METIS_NodeND(&n, xadj.data(), adjncy.data(), nullptr, options, perm.data(), iperm.data()) !=
        METIS_OK)
        throw Error("METIS_NodeND failed on the membrane mesh");
    // METIS: perm[new] = old, iperm[old] = new.
    return std::vector<int>(iperm.begin(), iperm.end());
#else
    (void)mesh;
    throw Error("this build of capflow has no METIS");
#endif
}

TriangleMesh reorder_nodes(const TriangleMesh& mesh, const std::vector<int>& new_index)
{
    TriangleMesh out;
    out.nodes.resize(mesh.nodes.size());
    for (std::size_t old = 0; old < mesh.nodes.size(); ++old)
        out.nodes[new_index[old]] = mesh.nodes[old];
    out.triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles)
        out.triangles.push_back({new_index[t[0]], new_index[t[1]], new_index[t[2]]});
    std::stable_sort(out.triangles.begin(), out.triangles.end(),
                     [](const std::array<int, 3>& a, const std::array<int, 3>& b) {
                         return *std::min_element(a.begin(), a.end()) <
                                *std::min_element(b.begin(), b.end());
                     });
    return out;
}

} // namespace capflow::membrane
