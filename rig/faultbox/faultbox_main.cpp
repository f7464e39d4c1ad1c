// hil-faultbox: a fault insertion unit on the CAN wire between the controller cabinet and the
// plant (docs/scenarios.md, "CAN faults"; docs/operating.md, "The fault box"). It forwards every
// frame between its two links (--cabinet: the side the speed controller is on; --plant: the
// simulator's drives) and acts out the scenario's CAN faults (can_fault_stage.hpp). A thin shell:
// the links are opened by URI (udp://, socketcan://), one Boost.Asio loop receives from both and
// sends on, and in real time a 1 ms timer releases delayed frames and makes the injections. It
// publishes its NodeHealth like every node, so that hil-rig waits for it.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <memory>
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

using namespace hil;
using faultbox::Side;
using std::chrono::nanoseconds;

namespace {

struct FaultboxOptions : node::NodeOptions {
  std::string scenario_path;
  std::string cabinet_uri;  ///< the link to the speed controller
  std::string plant_uri;    ///< the link to the simulator's drives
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
  }

  int Run() {
    const bool lockstep = o_.mode == node::Mode::kLockstep;
    spdlog::info("forwarding CAN between {} (cabinet) and {} (plant), {}: {} CAN fault(s) of the plan", o_.cabinet_uri,
                 o_.plant_uri, node::ModeName(o_.mode), bus_faults_);
    cabinet_->StartReceive(io_, [this](const can::CanFrame& f) { Take(Side::kToPlant, f); });
    plant_->StartReceive(io_, [this](const can::CanFrame& f) { Take(Side::kToCabinet, f); });
    if (!lockstep) ArmTick();
    PublishHealth();
    ArmHealth();
    io_.run();
    cabinet_->Stop();
    plant_->Stop();
    const faultbox::StageCounters& k = stage_.counters();
    spdlog::info(
        "stopped at plan time {:.3f} s: {} frames in, {} forwarded; lost {}, delayed {}, duplicated {}, reordered {}, "
        "corrupted {}, held {}, injected {}, overflow {}",
        static_cast<double>(stage_.now_ns()) * 1e-9, k.in, k.forwarded, k.lost, k.delayed, k.duplicated, k.reordered,
        k.corrupted, k.held, k.injected, k.overflow);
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

  void PublishHealth() {
    node::HealthCounters c;
    const faultbox::StageCounters& k = stage_.counters();
    c.messages_received = k.in;
    c.messages_sent = k.forwarded;
    c.errors = k.overflow + send_failures_;
    health_.Publish(hil_NODE_RUNNING, stats_, 0, c, nanoseconds(stage_.now_ns()), mono_.Now());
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
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hil-faultbox: forwards CAN between the controller cabinet and the plant, acting out the "
      "scenario's CAN faults",
      "hil-faultbox"};
  FaultboxOptions o;
  node::AddCommonOptions(app, o, "hil-faultbox", false);
  app.add_option("--scenario", o.scenario_path, "scenario file: its CAN faults and seed (default: built in, none)")
      ->check(CLI::ExistingFile);
  app.add_option("--cabinet", o.cabinet_uri, "CAN link to the controller cabinet (udp://..., socketcan://IFACE)")
      ->required();
  app.add_option("--plant", o.plant_uri, "CAN link to the plant's drives (udp://..., socketcan://IFACE)")->required();
  time::MonotonicClock mono;
  return node::RunMain(app, argc, argv, [&] {
    const node::NodeConfig c = node::StartNode(o, o.scenario_path);
    can::OpenResult cabinet = can::OpenBus(o.cabinet_uri);
    if (!cabinet.bus) throw config::ConfigError("--cabinet: " + cabinet.error);
    can::OpenResult plant = can::OpenBus(o.plant_uri);
    if (!plant.bus) throw config::ConfigError("--plant: " + plant.error);
    Faultbox box(o, c, std::move(cabinet.bus), std::move(plant.bus), mono);
    return box.Run();
  });
}
