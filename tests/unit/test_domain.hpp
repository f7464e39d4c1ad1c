// The DDS domain of the running test: leased (interfaces/dds/domain_lease.hpp) the first time
// a test asks and held until the next test asks or the process ends, so that tests of several
// executables, several ctest jobs and several build trees on one host never share a domain.
// Each GoogleTest test gets its own id, as ctest runs it in its own process.
#pragma once

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "interfaces/dds/domain_lease.hpp"

namespace hil::testing {

/// The current test's DDS domain id.
inline int TestDomain() {
  static std::optional<dds::DomainLease> lease;
  static std::string leased_for;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : std::string();
  if (!lease || name != leased_for) {
    dds::DomainLease next = dds::DomainLease::Acquire();  // before the last one goes: a new id
    lease.emplace(std::move(next));
    leased_for = name;
  }
  return lease->first();
}

}  // namespace hil::testing
