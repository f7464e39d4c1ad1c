// hil-domain-lease: runs a command holding a lease on DDS domain ids (domain_lease.hpp), for
// tests written as shell scripts. Every argument's "{domain}" becomes the first leased id, and
// HIL_DDS_DOMAIN is set to it; the command replaces this process and holds the lease until it
// and every child that kept the lock files open have ended.
//
//   hil-domain-lease [--count N] COMMAND [ARG...]
//
// Exit 2 (and no command run) on bad arguments or when no domain is free.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "interfaces/dds/domain_lease.hpp"

int main(int argc, char** argv) {
  hil::dds::DomainLeaseOptions o;
  int i = 1;
  // --count N (ids in the block, 1..16) and --highest H (the highest id leased, 1..232: a
  // secured rig's PKI covers 0..230).
  while (i + 1 < argc && (std::strcmp(argv[i], "--count") == 0 || std::strcmp(argv[i], "--highest") == 0)) {
    const bool count = std::strcmp(argv[i], "--count") == 0;
    char* end = nullptr;
    const long n = std::strtol(argv[i + 1], &end, 10);
    const long max = count ? 16 : 232;
    if (*argv[i + 1] == '\0' || *end != '\0' || n < 1 || n > max) {
      std::fprintf(stderr, "hil-domain-lease: %s: value '%s' is not valid: expected an integer 1..%ld\n", argv[i],
                   argv[i + 1], max);
      return 2;
    }
    (count ? o.count : o.highest) = static_cast<int>(n);
    i += 2;
  }
  if (i >= argc) {
    std::fprintf(
        stderr,
        "usage: hil-domain-lease [--count N] [--highest H] COMMAND [ARG...]  ({domain} in an ARG: the leased id)\n");
    return 2;
  }
  try {
    hil::dds::DomainLease lease = hil::dds::DomainLease::Acquire(o);
    const std::string id = std::to_string(lease.first());
    std::vector<std::string> args;
    for (int k = i; k < argc; ++k) {
      std::string a = argv[k];
      for (std::size_t p = a.find("{domain}"); p != std::string::npos; p = a.find("{domain}", p + id.size()))
        a.replace(p, 8, id);
      args.push_back(std::move(a));
    }
    std::vector<char*> cargv;
    for (std::string& a : args) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    ::setenv("HIL_DDS_DOMAIN", id.c_str(), 1);
    lease.Inherit();
    ::execvp(cargv[0], cargv.data());
    std::fprintf(stderr, "hil-domain-lease: cannot run '%s': %s\n", cargv[0], std::strerror(errno));
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-domain-lease: %s\n", e.what());
    return 2;
  }
}
