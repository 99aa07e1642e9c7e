// Trees split across groups of processes (sharded_training.h): the exchange of the grown trees.
#include <cstring>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/forest/sharded_training.h"

namespace tof::forest {
namespace {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
T take(const std::string& in, size_t& at) {
  if (at + sizeof(T) > in.size()) throw Error("exchangeTrees: a group's trees arrived cut short");
  T v;
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

/// This group's trees as bytes: per tree its index, depth, nodes (as they are in memory: every
/// process runs the same build, checked at start) and leaves.
std::string pack(const std::vector<Tree>& trees, const TreeGroups& groups) {
  std::string out;
  for (size_t t = 0; t < trees.size(); ++t) {
    if (!groups.grows(static_cast<int>(t))) continue;
    const Tree& tree = trees[t];
    put(out, static_cast<std::int64_t>(t));
    put(out, static_cast<std::int64_t>(tree.depth));
    put(out, static_cast<std::int64_t>(tree.nodes.size()));
    out.append(reinterpret_cast<const char*>(tree.nodes.data()), tree.nodes.size() * sizeof(Node));
    put(out, static_cast<std::int64_t>(tree.leaves.size()));
    for (const auto& leaf : tree.leaves) {
      put(out, static_cast<std::int64_t>(leaf.size()));
      out.append(reinterpret_cast<const char*>(leaf.data()), leaf.size() * sizeof(float));
    }
  }
  return out;
}

void unpack(const std::string& in, std::vector<Tree>& trees) {
  size_t at = 0;
  while (at < in.size()) {
    const auto t = take<std::int64_t>(in, at);
    if (t < 0 || t >= static_cast<std::int64_t>(trees.size())) throw Error("exchangeTrees: tree " + std::to_string(t) + " is not in the forest");
    Tree& tree = trees[static_cast<size_t>(t)];
    tree.depth = static_cast<int>(take<std::int64_t>(in, at));
    const auto nodes = static_cast<size_t>(take<std::int64_t>(in, at));
    if (at + nodes * sizeof(Node) > in.size()) throw Error("exchangeTrees: a group's trees arrived cut short");
    tree.nodes.resize(nodes);
    std::memcpy(tree.nodes.data(), in.data() + at, nodes * sizeof(Node));
    at += nodes * sizeof(Node);
    tree.leaves.resize(static_cast<size_t>(take<std::int64_t>(in, at)));
    for (auto& leaf : tree.leaves) {
      leaf.resize(static_cast<size_t>(take<std::int64_t>(in, at)));
      if (at + leaf.size() * sizeof(float) > in.size()) throw Error("exchangeTrees: a group's trees arrived cut short");
      std::memcpy(leaf.data(), in.data() + at, leaf.size() * sizeof(float));
      at += leaf.size() * sizeof(float);
    }
  }
}

}  // namespace

void exchangeTrees(std::vector<Tree>& trees, const TreeGroups& groups, distributed::Communicator& group) {
  if (groups.count <= 1) return;
  if (!groups.world) throw InvalidArgumentError("exchangeTrees: the groups' world is missing");
  distributed::Communicator& world = *groups.world;
  // The world rank of each group's first process.
  const std::vector<std::int64_t> leads = world.allgather(static_cast<std::int64_t>(group.rank() == 0 ? groups.index : -1));
  std::vector<int> leader(static_cast<size_t>(groups.count), -1);
  for (int r = 0; r < world.size(); ++r)
    if (leads[static_cast<size_t>(r)] >= 0) leader[static_cast<size_t>(leads[static_cast<size_t>(r)])] = r;
  for (int g = 0; g < groups.count; ++g) {
    if (leader[static_cast<size_t>(g)] < 0) throw InvalidArgumentError("exchangeTrees: group " + std::to_string(g) + " has no process");
    std::string bytes = g == groups.index && group.rank() == 0 ? pack(trees, groups) : std::string();
    world.broadcast(bytes, leader[static_cast<size_t>(g)]);
    if (g != groups.index) unpack(bytes, trees);
  }
}

}  // namespace tof::forest
