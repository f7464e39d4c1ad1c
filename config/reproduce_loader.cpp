#include "config/reproduce_loader.hpp"

namespace hil::config {

ReproduceParams ParseReproduceParams(std::string_view yaml_text, std::string_view source_name) {
  ReproduceParams r;
  const Range pos = Range::Positive(), nonneg = Range::NonNegative();
  const Range any{-1e9, 1e9, true, true};
  StrictDocument doc;
  CurveParams& c = r.curves;
  doc.AddSection("curves")
      .Bind("sine_base_m_per_min", &c.sine_base_m_per_min, pos)
      .Bind("sine_amplitude_m_per_min", &c.sine_amplitude_m_per_min, nonneg)
      .Bind("sine_period_s", &c.sine_period_s, pos)
      .Bind("ramp_start_m_per_min", &c.ramp_start_m_per_min, pos)
      .Bind("ramp_slope_m_per_min_per_s", &c.ramp_slope_m_per_min_per_s, any)
      .Bind("dive_start_m_per_min", &c.dive_start_m_per_min, nonneg)
      .Bind("dive_speed_m_per_min", &c.dive_speed_m_per_min, pos)
      .Bind("dive_rise_time_s", &c.dive_rise_time_s, pos);
  SpeedBenchParams& s = r.speed;
  doc.AddSection("speed")
      .Bind("duration_s", &s.duration_s, pos)
      .Bind("adjusting_period_s", &s.adjusting_period_s, nonneg)
      .Bind("sudden_start_s", &s.sudden_start_s, nonneg)
      .Bind("settle_band_fraction", &s.settle_band_fraction, Range::OpenClosed(0.0, 1.0));
  SyncBenchParams& y = r.sync;
  doc.AddSection("sync")
      .Bind("duration_s", &y.duration_s, pos)
      .Bind("speed_m_per_min", &y.speed_m_per_min, pos)
      .Bind("offset_start_s", &y.offset_start_s, nonneg)
      .Bind("transient_start_s", &y.transient_start_s, nonneg);
  for (auto [name, f] : {std::pair{"cable_units", &r.cable_units}, std::pair{"motor_units", &r.motor_units}}) {
    doc.AddSection(name)
        .Bind("lambda1_regular", &f->lambda1_regular, any)
        .Bind("lambda2_regular", &f->lambda2_regular, any)
        .Bind("lambda1_sudden", &f->lambda1_sudden, any)
        .Bind("lambda2_sudden", &f->lambda2_sudden, any)
        .Bind("sudden_duration_s", &f->sudden_duration_s, nonneg)
        .Bind("offset_step", &f->offset_step, any)
        .Bind("transient_base", &f->transient_base, any)
        .Bind("transient_step", &f->transient_step, any)
        .Bind("transient_duration_s", &f->transient_duration_s, nonneg);
  }
  AttitudeBenchParams& a = r.attitude;
  doc.AddSection("attitude")
      .Bind("start_depth_m", &a.start_depth_m, Range::Closed(1.0, 100.0))
      .Bind("target_depth_m", &a.target_depth_m, Range::Closed(1.0, 100.0))
      .Bind("speed_m_per_min", &a.speed_m_per_min, pos)
      .Bind("heel0_deg", &a.heel0_deg, Range::Closed(-10.0, 10.0))
      .Bind("trim0_deg", &a.trim0_deg, Range::Closed(-10.0, 10.0))
      .Bind("max_time_s", &a.max_time_s, pos)
      .Bind("hold_after_settle_s", &a.hold_after_settle_s, nonneg);
  for (auto [name, d] : {std::pair{"dive1", &r.dive1}, std::pair{"dive2", &r.dive2}}) {
    doc.AddSection(name)
        .Bind("from_m", &d->from_m, Range::Closed(1.0, 100.0))
        .Bind("to_m", &d->to_m, Range::Closed(1.0, 100.0))
        .Bind("speed_m_per_min", &d->speed_m_per_min, pos)
        .Bind("heel0_deg", &d->heel0_deg, Range::Closed(-10.0, 10.0))
        .Bind("trim0_deg", &d->trim0_deg, Range::Closed(-10.0, 10.0));
  }
  doc.AddSection("dives").Bind("settle_s", &r.dive_settle_s, nonneg);
  doc.Read(yaml_text, source_name);
  return r;
}

ReproduceParams LoadReproduceParams(const std::string& path) { return ParseReproduceParams(ReadTextFile(path), path); }

ReproduceParams DefaultReproduceParams() {
  return ParseReproduceParams(DefaultReproduceYaml(), "built-in reproduce.yaml");
}

}  // namespace hil::config
