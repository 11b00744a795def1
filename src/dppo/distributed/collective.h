// The collectives of a training run spread over processes: c10d's ProcessGroupGloo (the engine
// under torch.distributed's "gloo" backend) with a TCPStore rendezvous on rank 0's host. A process
// alone (World::size 1) needs no network and every collective is the identity.
//
// Every collective fails within the timeout instead of hanging: a rank that died or stopped
// answering is named (each rank publishes a heartbeat in the store; the survivors read it).
#pragma once

#include <torch/types.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dppo/distributed/world.h"

namespace dppo {

// A collective failed: the message names the lost or stuck rank where it can be told.
struct RankLost : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Collective {
 public:
  Collective();  // a process alone
  // Joins the ranks of `world`; returns once all have joined, throws RankLost after `timeout`.
  Collective(const World& world, std::chrono::milliseconds timeout);
  ~Collective();
  Collective(const Collective&) = delete;
  Collective& operator=(const Collective&) = delete;

  int rank() const { return world_.rank; }
  int size() const { return world_.size; }
  bool alone() const { return world_.size == 1; }

  // In place over all ranks (contiguous CPU tensors; one all-reduce for the list).
  void sum(std::vector<torch::Tensor> tensors);
  void max(std::vector<torch::Tensor> tensors);
  // Root's tensors (same shapes everywhere) or bytes on every rank.
  void broadcast(std::vector<torch::Tensor> tensors, int root = 0);
  std::string broadcast(const std::string& bytes, int root = 0);
  bool any(bool flag);  // true on every rank if it is true on one
  // Waits for every rank; at the end of a run, so that none leaves while another still needs it.
  void barrier();

 private:
  struct Group;
  World world_;
  std::unique_ptr<Group> group_;  // null when alone
};

}  // namespace dppo
