#include "rig/monitor/series_writer.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

#include "config/units.hpp"
#include "rig/web/panel_protocol.hpp"

namespace hil::rig {

SignalRow SignalsOf(const SeriesRow& r, double can_bus_load_pct) {
  using config::Signal;
  using config::SignalSlot;
  SignalRow s;
  s.t_s = r.t_s;
  s.phase = static_cast<int>(r.status.phase);
  s.state = static_cast<int>(r.status.state);
  auto& v = s.values;
  const auto set = [&](Signal k, double x, int winch = 0) { v[static_cast<std::size_t>(SignalSlot(k, winch))] = x; };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool profile = r.status.state != hil_MISSION_IDLE && r.status.state != hil_MISSION_READY;
  set(Signal::kDepth, r.status.depth_m);
  set(Signal::kPlannedDepth, r.status.planned_depth_m);
  set(Signal::kTrueDepth, r.truth.depth_m);
  set(Signal::kDepthError, profile ? r.status.depth_m - r.status.planned_depth_m : nan);
  set(Signal::kHeel, r.truth.heel_rad * kDegPerRad);
  set(Signal::kTrim, r.truth.trim_rad * kDegPerRad);
  set(Signal::kDepthRate, r.truth.depth_rate_m_per_s * 60.0);
  set(Signal::kSyncErrorTension, web::SyncErrorMPerMin(r.states, 0));
  set(Signal::kSyncErrorMooring, web::SyncErrorMPerMin(r.states, 4));
  set(Signal::kCanBusLoad, can_bus_load_pct);
  for (int w = 0; w < 8; ++w) {
    const double speed = r.states.speed_m_per_min[w], instr = r.instructions.speed_m_per_min[w];
    set(Signal::kWinchSpeed, speed, w);
    set(Signal::kWinchInstruction, instr, w);
    set(Signal::kWinchSpeedError, speed - instr, w);
    // In percent of an instruction of at least 0.1 m/min; none while the winch is asked to rest.
    set(Signal::kWinchSpeedErrorPct, std::abs(instr) >= 0.1 ? 100.0 * (speed - instr) / std::abs(instr) : nan, w);
    set(Signal::kValve, r.states.valve_v[w], w);
    set(Signal::kLoadPressure, r.states.load_pressure_pa[w], w);
    set(Signal::kCableTension, r.truth.cable_tension_n[w], w);
  }
  return s;
}

SeriesWriter::SeriesWriter(const std::string& path, std::int64_t step_period_ns, bool lockstep, SeriesRowSink* sink)
    : path_(path), step_period_ns_(step_period_ns), lockstep_(lockstep), sink_(sink) {
  if (path.empty()) return;
  file_.reset(std::fopen(path.c_str(), "w"));
  if (!file_) throw SeriesOpenError("cannot open '" + path + "' for writing");
  std::FILE* f = file_.get();
  std::fputs("t_s,depth_m,planned_depth_m,true_depth_m,heel_deg,trim_deg", f);
  for (int i = 1; i <= 8; ++i) std::fprintf(f, ",instr%d_m_per_min", i);
  for (int i = 1; i <= 8; ++i) std::fprintf(f, ",speed%d_m_per_min", i);
  std::fputs(",sync_error_tension_m_per_min,sync_error_mooring_m_per_min", f);
  for (int i = 1; i <= 8; ++i) std::fprintf(f, ",valve%d_v", i);
  std::fputc('\n', f);
}

std::size_t SeriesWriter::Slot(std::int64_t t) const {
  return static_cast<std::size_t>((t / step_period_ns_) % static_cast<std::int64_t>(kRing));
}

void SeriesWriter::TakeInstructions(const hil_WinchSpeedInstructions& i) {
  instr_ = i;
  have_instr_ = true;
  instr_ring_[Slot(i.sample_time_ns)] = i;
}

void SeriesWriter::TakeStates(const hil_WinchStates& s) {
  states_ = s;
  have_states_ = true;
  states_ring_[Slot(s.sample_time_ns)] = s;
}

std::optional<std::string> SeriesWriter::AddRow(const hil_GroundTruth& g, const hil_MissionStatus& status, double t_s) {
  if (!taking()) return std::nullopt;
  pending_.push_back({g, status, t_s});
  return Flush(false);
}

std::string SeriesWriter::Failed(int err) {
  file_.reset();  // the rows written so far stay; no more are written
  return "cannot write '" + path_ + "': " + std::strerror(err);
}

std::optional<std::string> SeriesWriter::Flush(bool all) {
  std::optional<std::string> error;
  while (taking() && !pending_.empty()) {
    const Row& r = pending_.front();
    const std::int64_t t = r.truth.sample_time_ns;
    const hil_WinchSpeedInstructions* in = &instr_;
    const hil_WinchStates* st = &states_;
    if (lockstep_) {
      const std::size_t k = Slot(t);
      // publish_time_ns > 0: a slot that has held a sample (an empty slot reads as time 0).
      const bool instr_at_t = instr_ring_[k].sample_time_ns == t && instr_ring_[k].publish_time_ns > 0;
      const bool states_at_t = states_ring_[k].sample_time_ns == t && states_ring_[k].publish_time_ns > 0;
      const bool lost = (!instr_at_t && have_instr_ && instr_.sample_time_ns > t) ||
                        (!states_at_t && have_states_ && states_.sample_time_ns > t);
      if (!(instr_at_t && states_at_t) && !lost && !all) return error;
      if (instr_at_t) in = &instr_ring_[k];
      if (states_at_t) st = &states_ring_[k];
      if (!(instr_at_t && states_at_t)) ++rows_incomplete_;
    }
    if (sink_) sink_->TakeRow({r.truth, r.status, *in, *st, r.t_s});
    if (std::FILE* f = file_.get()) {
      std::fprintf(f, "%.3f,%.4f,%.4f,%.4f,%.5f,%.5f", r.t_s, r.status.depth_m, r.status.planned_depth_m,
                   r.truth.depth_m, r.truth.heel_rad * kDegPerRad, r.truth.trim_rad * kDegPerRad);
      for (double v : in->speed_m_per_min) std::fprintf(f, ",%.5f", v);
      for (double v : st->speed_m_per_min) std::fprintf(f, ",%.5f", v);
      std::fprintf(f, ",%.5f,%.5f", web::SyncErrorMPerMin(*st, 0), web::SyncErrorMPerMin(*st, 4));
      for (double v : st->valve_v) std::fprintf(f, ",%.6f", v);
      std::fputc('\n', f);
      if (std::ferror(f)) error = Failed(errno);  // the sink still takes the rows
    }
    pending_.pop_front();
  }
  return error;
}

std::optional<std::string> SeriesWriter::Close() {
  std::optional<std::string> e = Flush(true);
  closed_ = true;
  if (e) return e;
  if (file_ && (std::fflush(file_.get()) != 0 || std::ferror(file_.get()))) return Failed(errno);
  if (file_ && std::fclose(file_.release()) != 0) return "cannot write '" + path_ + "': " + std::strerror(errno);
  return std::nullopt;
}

}  // namespace hil::rig
