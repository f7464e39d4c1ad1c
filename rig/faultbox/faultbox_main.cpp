// hil-faultbox: a fault insertion unit between the controller cabinet and the plant
// (docs/scenarios.md, "CAN faults" and "DDS faults"; docs/operating.md, "The fault box").
// - CAN: it forwards every frame between its two links (--cabinet: the side the speed controller
//   is on; --plant: the simulator's drives) and acts out the scenario's CAN faults
//   (can_fault_stage.hpp). The links are opened by URI (udp://, socketcan://), one Boost.Asio loop
//   receives from both and sends on, and in real time a 1 ms timer releases delayed frames and
//   makes the injections.
// - DDS: with --plant-domain other than --domain, it bridges the plant's topics between the two
//   domains and acts out the scenario's DDS faults (dds_bridge.hpp).
// Either half, or both. A thin shell; it publishes its NodeHealth like every node, so that
// hil-rig waits for it.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <algorithm>
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "interfaces/can/bus.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/time/clock.hpp"
#include "interfaces/time/loop_stats.hpp"
#include "rig/faultbox/can_fault_stage.hpp"
#include "rig/faultbox/dds_bridge.hpp"

using namespace hil;
using faultbox::Side;
using std::chrono::nanoseconds;

namespace {

struct FaultboxOptions : node::NodeOptions {
  std::string scenario_path;
  std::string cabinet_uri;  ///< the link to the speed controller
  std::string plant_uri;    ///< the link to the simulator's drives
  int plant_domain = -1;    ///< the plant's DDS domain (-1 or --domain's: no DDS bridge)
};

class Faultbox {
 public:
  Faultbox(const FaultboxOptions& o, const node::NodeConfig& c, std::unique_ptr<can::CanBus> cabinet,
           std::unique_ptr<can::CanBus> plant, time::Clock& mono)
      : o_(o),
        cabinet_(std::move(cabinet)),
        plant_(std::move(plant)),
        mono_(mono),
        stage_(c.scenario.faults, c.scenario.seed, o.mode == node::Mode::kLockstep, can::kSyncPeriodNs,
               c.params.can.bitrate_bps),
        part_(o.dds),
        health_(part_, o.name, hil_ROLE_OTHER, std::chrono::milliseconds(1)),
        tick_(io_),
        health_timer_(io_) {
    for (const config::FaultSpec& f : c.scenario.faults) bus_faults_ += config::IsBusFault(f.kind) ? 1 : 0;
    // Lockstep: health every --health-period of the plan's time, which the bridge reads from the
    // simulator's ticks (hil-monitor judges a node's health by simulated time there). The bridge's
    // thread hands the time to the loop's.
    const std::int64_t health_ns = time::FromSeconds(o.health_period_s).count();
    if (o.plant_domain >= 0 && o.plant_domain != o.dds.domain_id)
      bridge_.emplace(o.dds, dds::DdsConfig{o.plant_domain, o.dds.profile}, c.scenario.faults, c.scenario.seed,
                      o.mode == node::Mode::kLockstep, time::FromSeconds(c.params.rates.planner_period_s).count(), mono,
                      [this, health_ns](std::int64_t plan_ns) {
                        bridge_plan_ns_.store(plan_ns);
                        if (plan_ns < next_bridge_health_ns_.load()) return;
                        next_bridge_health_ns_.store(plan_ns + health_ns);
                        boost::asio::post(io_, [this, plan_ns] { PublishHealth(plan_ns); });
                      });
  }

  int Run() {
    const bool lockstep = o_.mode == node::Mode::kLockstep;
    if (cabinet_) {
      spdlog::info("forwarding CAN between {} (cabinet) and {} (plant), {}: {} CAN fault(s) of the plan",
                   o_.cabinet_uri, o_.plant_uri, node::ModeName(o_.mode), bus_faults_);
      cabinet_->StartReceive(io_, [this](const can::CanFrame& f) { Take(Side::kToPlant, f); });
      plant_->StartReceive(io_, [this](const can::CanFrame& f) { Take(Side::kToCabinet, f); });
      if (!lockstep) ArmTick();
    }
    PublishHealth();
    ArmHealth();
    io_.run();
    if (cabinet_) {
      cabinet_->Stop();
      plant_->Stop();
      const faultbox::StageCounters& k = stage_.counters();
      spdlog::info(
          "stopped at plan time {:.3f} s: {} frames in, {} forwarded; lost {}, delayed {}, duplicated {}, reordered "
          "{}, corrupted {}, held {}, injected {}, overflow {}",
          static_cast<double>(stage_.now_ns()) * 1e-9, k.in, k.forwarded, k.lost, k.delayed, k.duplicated, k.reordered,
          k.corrupted, k.held, k.injected, k.overflow);
    }
    if (bridge_) {
      const faultbox::BridgeCounters b = bridge_->counters();
      const faultbox::DdsStageCounters d = bridge_->stage_counters();
      spdlog::info(
          "DDS bridge: {} samples in, {} forwarded; sensor readings lost {}, delayed {}, replayed {}, altered {}, "
          "overflow {}; {} lockstep ticks told their sample is lost",
          b.in, b.forwarded, d.lost, d.delayed, d.replayed, d.altered, d.overflow, b.ticks_without_sensors);
      bridge_.reset();
    }
    health_.Leave();
    return node::kExitOk;
  }

 private:
  // The plan's time in real time: since the drives' first frame (the simulator boots them at its
  // t = 0); 0 before it.
  std::int64_t PlanTime(Side to) {
    const std::int64_t now = mono_.Now().count();
    if (!origin_set_ && to == Side::kToCabinet) {
      origin_ns_ = now;
      origin_set_ = true;
    }
    return origin_set_ ? now - origin_ns_ : 0;
  }

  void Take(Side to, const can::CanFrame& f) {
    out_.Clear();
    const bool lockstep = o_.mode == node::Mode::kLockstep;
    stage_.OnFrame(to, f, lockstep ? 0 : PlanTime(to), out_);
    Send();
    // Lockstep: health every --health-period of the plan's time too (hil-monitor judges a
    // node's health by simulated time there).
    if (lockstep && stage_.now_ns() >= next_plan_health_ns_) {
      PublishHealth();
      next_plan_health_ns_ = stage_.now_ns() + time::FromSeconds(o_.health_period_s).count();
    }
  }

  void Send() {
    for (const faultbox::Forward& x : out_) {
      can::CanBus& bus = x.to == Side::kToPlant ? *plant_ : *cabinet_;
      if (bus.Send(x.frame) != can::SendResult::kOk) ++send_failures_;
    }
  }

  void ArmTick() {
    tick_.expires_after(std::chrono::milliseconds(1));
    tick_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      if (origin_set_) {
        out_.Clear();
        stage_.Tick(mono_.Now().count() - origin_ns_, out_);
        Send();
      }
      ArmTick();
    });
  }

  // The plan's time as either half last saw it.
  void PublishHealth() { PublishHealth(std::max(stage_.now_ns(), bridge_plan_ns_.load())); }
  void PublishHealth(std::int64_t plan_ns) {
    node::HealthCounters c;
    const faultbox::StageCounters& k = stage_.counters();
    c.messages_received = k.in;
    c.messages_sent = k.forwarded;
    c.errors = k.overflow + send_failures_;
    if (bridge_) {
      const faultbox::BridgeCounters b = bridge_->counters();
      c.messages_received += b.in;
      c.messages_sent += b.forwarded;
      c.errors += bridge_->stage_counters().overflow;
    }
    health_.Publish(hil_NODE_RUNNING, stats_, 0, c, nanoseconds(plan_ns), mono_.Now());
  }

  // Health every --health-period of wall time; the stop request is looked at every 50 ms.
  void ArmHealth() {
    health_timer_.expires_after(std::chrono::milliseconds(50));
    health_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      if (node::StopRequested()) {
        io_.stop();
        return;
      }
      const nanoseconds now = mono_.Now();
      if (now - last_health_ >= time::FromSeconds(o_.health_period_s)) {
        PublishHealth();
        last_health_ = now;
      }
      ArmHealth();
    });
  }

  FaultboxOptions o_;
  std::size_t bus_faults_ = 0;
  std::unique_ptr<can::CanBus> cabinet_, plant_;
  time::Clock& mono_;
  faultbox::CanFaultStage stage_;
  faultbox::ForwardOut out_;
  dds::Participant part_;
  node::HealthPublisher health_;
  time::LoopStats stats_;
  boost::asio::io_context io_;
  boost::asio::steady_timer tick_, health_timer_;
  nanoseconds last_health_{0};
  std::int64_t next_plan_health_ns_ = 0;
  bool origin_set_ = false;
  std::int64_t origin_ns_ = 0;
  std::uint64_t send_failures_ = 0;
  std::atomic<std::int64_t> next_bridge_health_ns_{0};  ///< lockstep: the plan's time of the next health
  std::atomic<std::int64_t> bridge_plan_ns_{0};         ///< lockstep: the last tick's time the bridge passed
  std::optional<faultbox::DdsBridge> bridge_;           ///< the DDS half (a plant domain of its own)
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hil-faultbox: forwards CAN frames and DDS samples between the controller cabinet and the plant, acting out "
      "the scenario's CAN and DDS faults",
      "hil-faultbox"};
  FaultboxOptions o;
  node::AddCommonOptions(app, o, "hil-faultbox", false);
  app.add_option("--scenario", o.scenario_path, "scenario file: its CAN faults and seed (default: built in, none)")
      ->check(CLI::ExistingFile);
  app.add_option("--cabinet", o.cabinet_uri,
                 "CAN link to the controller cabinet (udp://..., socketcan://IFACE; empty: no CAN half)");
  app.add_option("--plant", o.plant_uri, "CAN link to the plant's drives (udp://..., socketcan://IFACE; empty: none)");
  app.add_option("--plant-domain", o.plant_domain,
                 "the plant's DDS domain: bridged to --domain with the scenario's DDS faults (default -1: no DDS half)")
      ->check(CLI::Range(-1, dds::kMaxDomainId));
  time::MonotonicClock mono;
  return node::RunMain(app, argc, argv, [&] {
    const node::NodeConfig c = node::StartNode(o, o.scenario_path);
    if (o.cabinet_uri.empty() != o.plant_uri.empty())
      throw config::ConfigError(std::string(o.cabinet_uri.empty() ? "--cabinet" : "--plant") +
                                ": missing; the CAN half needs both links, --cabinet and --plant (or neither)");
    const bool bridges = o.plant_domain >= 0 && o.plant_domain != o.dds.domain_id;
    if (o.cabinet_uri.empty() && !bridges)
      throw config::ConfigError(
          "--cabinet, --plant, --plant-domain: nothing to do; expected two CAN links, or a --plant-domain other than "
          "--domain (" +
          std::to_string(o.dds.domain_id) + "), or both");
    std::unique_ptr<can::CanBus> cabinet_bus, plant_bus;
    if (!o.cabinet_uri.empty()) {
      can::OpenResult cabinet = can::OpenBus(o.cabinet_uri);
      if (!cabinet.bus) throw config::ConfigError("--cabinet: " + cabinet.error);
      can::OpenResult plant = can::OpenBus(o.plant_uri);
      if (!plant.bus) throw config::ConfigError("--plant: " + plant.error);
      cabinet_bus = std::move(cabinet.bus);
      plant_bus = std::move(plant.bus);
    }
    Faultbox box(o, c, std::move(cabinet_bus), std::move(plant_bus), mono);
    return box.Run();
  });
}
