// Composition (docs/graph-format.md, "Interfaces, subgraphs and groups"): a graph used as a node.
// A `Subgraph` node names a graph file; a `Group` node holds its graph inline. Either node's
// ports and params are its inner graph's interface. Before evaluation a graph is flattened: every
// composite node is replaced by its inner nodes, with ids "outer/inner", its param values written
// into the inner params they drive and its ports rewired to the inner ports. The evaluator and
// the cache then see plain nodes keyed by content, so two instances with the same values share
// their work.
#pragma once

#include <memory>
#include <string>

#include "graph/error.hpp"
#include "graph/graph.hpp"

namespace grotto::graph {

inline constexpr const char* kSubgraphType = "Subgraph";
inline constexpr const char* kGroupType = "Group";
inline constexpr std::size_t kMaxNestingDepth = 32;  // files or groups inside each other

// Registers the Subgraph and Group node types (their declarations list only what every instance
// has; each instance's own declaration comes from make_composite).
void register_composite_types(Registry& registry);

// The declaration of a composite node from its body's interface: Subgraph gets its `path` param
// first, then every exposed param; the ports are the interface ports (an input is required when
// an inner input it feeds is).
std::shared_ptr<const Composite> make_composite(std::shared_ptr<const Graph> body,
                                                const std::string& type, std::string path);

// A file path written in a graph whose file is in `dir`, checked against `files`: relative to
// `dir`; refused if absolute or if it leads outside files.top_dir, unless it is inside one of
// files.asset_roots. Returns the absolute, normalised path. The message says which path and why.
Expected<std::string> resolve_file_path(const FileContext& files, const std::string& dir,
                                        const std::string& raw);

// The graph with every composite node expanded (recursively), ids joined by '/'. File-path
// params become relative to the top-level graph's folder (the flat graph's file context), after
// the check above. The top-level interface is kept, its targets turned into inner ids. Errors
// name the node and param.
Expected<Graph> flatten(const Graph& graph);

// Collapses the nodes `ids` of `graph` into one Group node `group_id` (the editor's Ctrl+G). Its
// interface is inferred from the links the selection cuts: one input per outside output feeding
// the selection (bound to every inner input it fed), one output per inner output feeding
// outside; names are the inner port names, made unique. Exposed params of `graph` that drove
// selected nodes now drive the group's own exposed params of the same names. The group sits at
// the selection's top-left corner. Inner ids are kept. Errors leave `graph` unchanged.
Status group_nodes(Graph& graph, const std::vector<std::string>& ids, const std::string& group_id);

// The inverse: replaces the Group node `id` by its inner nodes (their params as the group's
// values set them), renamed `id_inner` where an id is taken, links and exposed params rewired.
// Returns the ids of the nodes put back.
Expected<std::vector<std::string>> ungroup(Graph& graph, const std::string& id);

// True when a graph holds a Subgraph or Group node.
bool has_composites(const Graph& graph);

}  // namespace grotto::graph
