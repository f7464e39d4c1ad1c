// The paper's own numbers, printed beside the rig's (Tables 1-4, 6-7 of Xia et al. 2018).
#pragma once

#include <array>

namespace hil::rig::paper {

/// Table 1 per curve (sinusoidal, ramp, diving): avg, max steady error, max overshoot (m/min).
inline constexpr std::array<std::array<double, 3>, 3> kTable1Absmc{
    {{0.0097, 0.0168, 0.0001}, {0.0046, 0.0242, 0.0002}, {0.0022, 0.0068, 0.0001}}};
inline constexpr std::array<std::array<double, 3>, 3> kTable1Pid{
    {{0.0451, 0.0733, 0.2214}, {0.0202, 0.0479, 0.3439}, {0.0099, 0.0293, 0.3409}}};
/// Table 2 per curve: max abs error (m/min), adjustment period (s), oscillation times.
inline constexpr std::array<std::array<double, 3>, 3> kTable2Absmc{
    {{0.1828, 0.13, 1}, {0.1013, 0.12, 1}, {0.1425, 0.15, 1}}};
inline constexpr std::array<std::array<double, 3>, 3> kTable2Pid{
    {{0.2324, 0.45, 3}, {0.1598, 0.42, 3}, {0.1911, 0.62, 4}}};
/// Tables 3 and 4: average speeds V1..V4 and e_1j (m/min) after 7.5 s.
inline constexpr std::array<double, 4> kTable3Speeds{1.805, 1.611, 1.420, 1.232};
inline constexpr std::array<double, 3> kTable3E1{0.194, 0.385, 0.573};
inline constexpr std::array<double, 4> kTable4Speeds{1.604, 1.575, 1.501, 1.427};
inline constexpr std::array<double, 3> kTable4E1{0.029, 0.103, 0.177};
/// Tables 6 and 7: avg, max, min of |depth error| (m), |velocity error| (m/min), (%),
/// |heel| and |trim| (deg).
inline constexpr std::array<std::array<double, 3>, 5> kTable6{
    {{0.268, 0.437, 0.001}, {0.025, 0.042, 0.011}, {1.67, 2.80, 0.73}, {0.569, 0.642, 0.472}, {0.314, 0.352, 0.277}}};
inline constexpr std::array<std::array<double, 3>, 5> kTable7{
    {{0.327, 0.479, 0.001}, {0.051, 0.066, 0.030}, {2.55, 3.30, 1.5}, {0.476, 0.683, 0.308}, {0.119, 0.151, 0.091}}};

}  // namespace hil::rig::paper
