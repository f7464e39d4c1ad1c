// Writes the MCAP seed of the mcap_reader fuzz target: the schemas and channels of a real
// recording and its first MESSAGES messages (default 2) per channel, read with McapReader and
// written again by the rig's own McapWriter, so the seed is small and a file the rig writes.
//   fuzz_mcap_seed RECORDING.mcap OUT.mcap [MESSAGES]
// With --dump it prints the first MESSAGES messages per channel as "topic<TAB>data" lines
// instead (tests/fuzz/make_seeds.py builds the dds_validate seeds from them):
//   fuzz_mcap_seed --dump RECORDING.mcap [MESSAGES]
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "rig/record/mcap_reader.hpp"
#include "rig/record/mcap_writer.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s RECORDING.mcap OUT.mcap [MESSAGES]\n", argv[0]);
    return 2;
  }
  const bool dump = std::string(argv[1]) == "--dump";
  const int per_channel = argc > 3 ? std::atoi(argv[3]) : 2;
  hil::record::McapReader in;
  if (const auto st = in.Open(argv[dump ? 2 : 1]); !st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  if (dump) {
    std::map<std::uint16_t, int> shown;
    hil::record::McapMessage m;
    while (in.Next(m))
      if (shown[m.channel_id]++ < per_channel)
        std::printf("%s\t%s\n", in.channels().at(m.channel_id).topic.c_str(), m.data.c_str());
    return in.status() ? 0 : 1;
  }
  hil::record::McapWriter out;
  if (const auto st = out.Open(argv[2]); !st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  std::map<std::uint16_t, std::uint16_t> schema_of, channel_of;  // ids in the input -> output
  std::map<std::uint16_t, int> written;
  hil::record::McapMessage m;
  while (in.Next(m)) {
    for (const auto& [id, s] : in.schemas())
      if (!schema_of.count(id)) schema_of[id] = out.AddSchema(s.name, s.encoding, s.data);
    for (const auto& [id, c] : in.channels())
      if (!channel_of.count(id))
        channel_of[id] =
            out.AddChannel(c.schema_id ? schema_of[c.schema_id] : 0, c.topic, c.message_encoding, c.metadata);
    if (written[m.channel_id]++ >= per_channel) continue;
    if (const auto st = out.Write(channel_of[m.channel_id], m.sequence, static_cast<std::int64_t>(m.log_time_ns),
                                  static_cast<std::int64_t>(m.publish_time_ns), std::string_view(m.data));
        !st) {
      std::fprintf(stderr, "%s\n", st.message().c_str());
      return 1;
    }
  }
  if (const auto st = out.Close(); !st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  return in.status() ? 0 : 1;
}
