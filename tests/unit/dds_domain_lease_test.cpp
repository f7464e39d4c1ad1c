// DDS domain leases: two holders never get the same id, a block is consecutive, a released id
// is free again, a full range is refused with a message naming it, and a lease ends with the
// process that held it. Each test leases in a folder of its own, apart from every real lease.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "interfaces/dds/domain_lease.hpp"

namespace hil::dds {
namespace {

class DomainLeaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/hil-domain-lease-test-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  DomainLeaseOptions In(int lowest, int highest, int count = 1) const {
    // Ports are not looked at: other programs on the host may use these ids without a lease.
    return DomainLeaseOptions{.count = count, .lowest = lowest, .highest = highest, .dir = dir_, .skip_in_use = false};
  }
  std::string dir_;
};

TEST_F(DomainLeaseTest, TwoLeasesNeverShareAnId) {
  DomainLease a = DomainLease::Acquire(In(10, 11));
  DomainLease b = DomainLease::Acquire(In(10, 11));
  EXPECT_NE(a.first(), b.first());
  EXPECT_GE(std::min(a.first(), b.first()), 10);
  EXPECT_LE(std::max(a.first(), b.first()), 11);
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/hil-dds-domain-10.lock"));
}

TEST_F(DomainLeaseTest, ABlockIsConsecutiveAndSkipsAHeldId) {
  DomainLease held = DomainLease::Acquire(In(21, 21));
  DomainLease block = DomainLease::Acquire(In(20, 24, 3));
  EXPECT_EQ(block.count(), 3);
  EXPECT_EQ(block.first(), 22) << "20..22 and 21..23 contain the held 21";
}

TEST_F(DomainLeaseTest, AReleasedIdIsFreeAgain) {
  int id = -1;
  {
    DomainLease a = DomainLease::Acquire(In(30, 30));
    id = a.first();
    EXPECT_THROW(DomainLease::Acquire(In(30, 30)), std::runtime_error);
  }
  EXPECT_EQ(DomainLease::Acquire(In(30, 30)).first(), id);
}

TEST_F(DomainLeaseTest, AMovedLeaseKeepsItsIdAndTheSourceHoldsNone) {
  DomainLease a = DomainLease::Acquire(In(40, 40));
  DomainLease b = std::move(a);
  EXPECT_EQ(b.first(), 40);
  EXPECT_EQ(a.count(), 0);  // NOLINT(bugprone-use-after-move): a moved-from lease is empty
  EXPECT_THROW(DomainLease::Acquire(In(40, 40)), std::runtime_error) << "still held by b";
}

TEST_F(DomainLeaseTest, AFullRangeIsRefusedNamingTheRangeAndTheFolder) {
  DomainLease a = DomainLease::Acquire(In(50, 51, 2));
  try {
    DomainLease::Acquire(In(50, 51));
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("50..51"), std::string::npos) << what;
    EXPECT_NE(what.find(dir_), std::string::npos) << what;
  }
}

TEST_F(DomainLeaseTest, ARangeOutsideCyclonesPortMappingIsRefused) {
  EXPECT_THROW(DomainLease::Acquire(In(200, 233)), std::invalid_argument);
  EXPECT_THROW(DomainLease::Acquire(In(5, 6, 3)), std::invalid_argument);
  EXPECT_THROW(DomainLease::Acquire(In(5, 6, 0)), std::invalid_argument);
}

TEST_F(DomainLeaseTest, AnotherProcessSeesTheLeaseUntilItsHolderEnds) {
  int ready[2], done[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(done), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    DomainLease l = DomainLease::Acquire(In(60, 60));
    char c = 'r';
    (void)!::write(ready[1], &c, 1);
    (void)!::read(done[0], &c, 1);  // holds the lease until told, then ends without releasing
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_THROW(DomainLease::Acquire(In(60, 60)), std::runtime_error) << "the child holds 60";
  (void)!::write(done[1], &c, 1);
  int st = 0;
  ASSERT_EQ(::waitpid(child, &st, 0), child);
  EXPECT_EQ(DomainLease::Acquire(In(60, 60)).first(), 60) << "the kernel dropped the lock with the child";
}

TEST_F(DomainLeaseTest, AnIdWhosePortsSomeoneBoundWithoutALeaseIsSkipped) {
  // Domain 231's first discovery port, bound here as a program on a fixed --domain 231 would.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(7400 + 250 * 231 + 10);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    GTEST_SKIP() << "port " << 7400 + 250 * 231 + 10 << " is taken already";
  }
  EXPECT_TRUE(DomainPortsInUse(231));
  DomainLeaseOptions o = In(231, 232);
  o.skip_in_use = true;
  if (!DomainPortsInUse(232)) {
    EXPECT_EQ(DomainLease::Acquire(o).first(), 232);
  }
  o.highest = 231;
  EXPECT_THROW(DomainLease::Acquire(o), std::runtime_error);
  ::close(fd);
}

TEST(DomainLeaseDir, IsTheGivenFolderElseTheEnvironmentsElseTmp) {
  EXPECT_EQ(DomainLeaseDir("/x"), "/x");
  ::setenv("HIL_DOMAIN_LEASE_DIR", "/from/env", 1);
  EXPECT_EQ(DomainLeaseDir(), "/from/env");
  ::unsetenv("HIL_DOMAIN_LEASE_DIR");
  EXPECT_EQ(DomainLeaseDir(), "/tmp");
}

}  // namespace
}  // namespace hil::dds
