#include "dppo/distributed/collective.h"

#ifndef USE_C10D_GLOO
#define USE_C10D_GLOO  // the header declares ProcessGroupGloo only with it
#endif
#include <torch/torch.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <thread>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

namespace dppo {

namespace {

using std::chrono::milliseconds;

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string message_of(const std::exception& e) {
  if (const auto* c10 = dynamic_cast<const c10::Error*>(&e)) {
    return first_line(c10->what_without_backtrace());
  }
  return first_line(e.what());
}

std::vector<uint8_t> bytes_of(const std::string& text) { return {text.begin(), text.end()}; }

std::string heartbeat_key(int rank) { return "dppo/heartbeat/" + std::to_string(rank); }

// A heartbeat: how many beats a rank has sent and how many collectives it has entered.
struct Beat {
  int64_t beats = -1;  // -1: the rank never joined
  int64_t collectives = 0;
};

}  // namespace

struct Collective::Group {
  Group(const World& w, milliseconds t) : world(w), timeout(t) {
    beat_interval = std::clamp(timeout / 20, milliseconds(50), milliseconds(1000));
    store = connect_store(world.rank == 0);
    beating = std::thread([this] { send_heartbeats(); });
    try {
      auto options = c10d::ProcessGroupGloo::Options::create(timeout);
      options->threads = 1;  // dppo waits for each collective before the next one
      const char* interface = std::getenv("GLOO_SOCKET_IFNAME");
      options->devices.push_back(
          interface && *interface ? c10d::ProcessGroupGloo::createDeviceForInterface(interface)
                                  : c10d::ProcessGroupGloo::createDefaultDevice());
      gloo = c10::make_intrusive<c10d::ProcessGroupGloo>(store, world.rank, world.size, options);
    } catch (const std::exception& e) {
      stop_heartbeats();
      throw RankLost(diagnose("joining", message_of(e)));
    }
  }
  ~Group() { stop_heartbeats(); }

  c10::intrusive_ptr<c10d::TCPStore> connect_store(bool server) const {
    c10d::TCPStoreOptions options;
    options.port = world.master_port;
    options.isServer = server;
    options.waitWorkers = false;
    options.timeout = timeout;
    try {
      return c10::make_intrusive<c10d::TCPStore>(world.master_addr, options);
    } catch (const std::exception& e) {
      const std::string where = world.master_addr + ":" + std::to_string(world.master_port);
      throw RankLost(
          server ? "rank 0 cannot serve the rendezvous on " + where + " (" + message_of(e) + ")"
                 : "rank 0's rendezvous at " + where + " does not answer within " +
                       std::to_string(timeout.count() / 1000) + " s (" + message_of(e) + ")");
    }
  }

  // Runs one collective: `start` returns the c10d work, waited for at most the timeout.
  template <typename Start>
  void run(const char* what, Start&& start) {
    ++collectives;
    try {
      start()->wait(timeout);
    } catch (const std::exception& e) {
      throw RankLost(diagnose(what, message_of(e)));
    }
  }

  void send_heartbeats() {
    try {
      const auto client = connect_store(false);
      std::unique_lock<std::mutex> lock(mutex);
      for (int64_t beat = 0; !stopping; ++beat) {
        client->set(heartbeat_key(world.rank),
                    bytes_of(std::to_string(beat) + " " + std::to_string(collectives.load())));
        wake.wait_for(lock, beat_interval, [this] { return stopping; });
      }
    } catch (const std::exception&) {
      // the store is gone (rank 0 left): the main thread's next collective says so
    }
  }

  void stop_heartbeats() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stopping = true;
    }
    wake.notify_all();
    if (beating.joinable()) beating.join();
  }

  std::vector<Beat> read_heartbeats() const {
    std::vector<Beat> beats(world.size);
    for (int r = 0; r < world.size; ++r) {
      if (!store->check({heartbeat_key(r)})) continue;
      const auto value = store->get(heartbeat_key(r));
      std::istringstream in(std::string(value.begin(), value.end()));
      in >> beats[r].beats >> beats[r].collectives;
    }
    return beats;
  }

  // Which rank failed the collective: one whose heartbeat stopped is lost; one that beats but
  // has entered fewer collectives than this rank is stuck.
  std::string diagnose(const std::string& what, const std::string& error) const {
    const std::string head = "rank " + std::to_string(world.rank) +
                             ": the distributed run failed " +
                             (what == "joining" ? "while joining" : "in " + what) + ": ";
    std::string verdict;
    try {
      const auto before = read_heartbeats();
      std::this_thread::sleep_for(3 * beat_interval);
      const auto after = read_heartbeats();
      for (int r = 0; r < world.size; ++r) {
        if (r == world.rank) continue;
        const std::string name = "rank " + std::to_string(r);
        if (after[r].beats < 0) {
          verdict += name + " never joined; ";
        } else if (after[r].beats == before[r].beats) {
          verdict += name + " is lost (its heartbeat stopped); ";
        } else if (after[r].collectives < collectives.load()) {
          verdict += name + " is alive but stuck before collective " +
                     std::to_string(collectives.load()) + " (it is at " +
                     std::to_string(after[r].collectives) + "); ";
        }
      }
      if (verdict.empty()) verdict = "every other rank is alive; ";
    } catch (const std::exception&) {
      verdict = "rank 0 is lost (its rendezvous at " + world.master_addr + ":" +
                std::to_string(world.master_port) + " does not answer); ";
    }
    return head + verdict + "c10d: " + error;
  }

  World world;
  milliseconds timeout;
  milliseconds beat_interval{1000};
  c10::intrusive_ptr<c10d::TCPStore> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> gloo;
  std::atomic<int64_t> collectives{0};
  std::thread beating;
  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
};

Collective::Collective() = default;

Collective::Collective(const World& world, milliseconds timeout) : world_(world) {
  if (!world.alone()) group_ = std::make_unique<Group>(world, timeout);
}

Collective::~Collective() = default;

namespace {

// One flat buffer for a list of tensors of one dtype, and the way back.
torch::Tensor flatten(const std::vector<torch::Tensor>& tensors) {
  std::vector<torch::Tensor> rows;
  rows.reserve(tensors.size());
  for (const auto& t : tensors) {
    if (t.scalar_type() != tensors.front().scalar_type()) {
      throw std::invalid_argument("Collective: tensors of one call must share a dtype");
    }
    rows.push_back(t.reshape({-1}));
  }
  return torch::cat(rows);
}

void unflatten(const torch::Tensor& flat, std::vector<torch::Tensor>& tensors) {
  int64_t offset = 0;
  for (auto& t : tensors) {
    t.copy_(flat.slice(0, offset, offset + t.numel()).view(t.sizes()));
    offset += t.numel();
  }
}

}  // namespace

void Collective::sum(std::vector<torch::Tensor> tensors) {
  if (alone() || tensors.empty()) return;
  std::vector<torch::Tensor> flat{flatten(tensors)};
  group_->run("an all-reduce (sum)", [&] { return group_->gloo->allreduce(flat); });
  unflatten(flat[0], tensors);
}

void Collective::max(std::vector<torch::Tensor> tensors) {
  if (alone() || tensors.empty()) return;
  std::vector<torch::Tensor> flat{flatten(tensors)};
  c10d::AllreduceOptions options;
  options.reduceOp = c10d::ReduceOp::MAX;
  group_->run("an all-reduce (max)", [&] { return group_->gloo->allreduce(flat, options); });
  unflatten(flat[0], tensors);
}

void Collective::broadcast(std::vector<torch::Tensor> tensors, int root) {
  if (alone() || tensors.empty()) return;
  std::vector<torch::Tensor> flat{flatten(tensors)};
  c10d::BroadcastOptions options;
  options.rootRank = root;
  group_->run("a broadcast", [&] { return group_->gloo->broadcast(flat, options); });
  unflatten(flat[0], tensors);
}

std::string Collective::broadcast(const std::string& bytes, int root) {
  if (alone()) return bytes;
  auto length = torch::tensor({static_cast<int64_t>(bytes.size())}, torch::kLong);
  broadcast({length}, root);
  auto buffer = torch::zeros({length.item<int64_t>()}, torch::kUInt8);
  if (rank() == root) std::memcpy(buffer.data_ptr(), bytes.data(), bytes.size());
  if (buffer.numel() > 0) broadcast({buffer}, root);
  return {static_cast<const char*>(buffer.data_ptr()), static_cast<size_t>(buffer.numel())};
}

bool Collective::any(bool flag) {
  if (alone()) return flag;
  auto value = torch::tensor({flag ? 1 : 0}, torch::kInt);
  max({value});
  return value.item<int>() > 0;
}

void Collective::barrier() {
  if (alone()) return;
  group_->run("a barrier", [&] { return group_->gloo->barrier(); });
}

}  // namespace dppo
