// The parts of the MCAP format (https://mcap.dev/spec) that McapWriter and McapReader share.
#pragma once

#include <cstdint>

namespace hil::record::mcap {

/// The magic at the start and at the end of every MCAP file.
inline constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// Record opcodes (spec "Records"); 0x10..0x7F are reserved, 0x80..0xFF private.
inline constexpr std::uint8_t kOpHeader = 0x01;
inline constexpr std::uint8_t kOpFooter = 0x02;
inline constexpr std::uint8_t kOpSchema = 0x03;
inline constexpr std::uint8_t kOpChannel = 0x04;
inline constexpr std::uint8_t kOpMessage = 0x05;
inline constexpr std::uint8_t kOpChunk = 0x06;
inline constexpr std::uint8_t kOpMessageIndex = 0x07;
inline constexpr std::uint8_t kOpChunkIndex = 0x08;
inline constexpr std::uint8_t kOpAttachment = 0x09;
inline constexpr std::uint8_t kOpAttachmentIndex = 0x0A;
inline constexpr std::uint8_t kOpStatistics = 0x0B;
inline constexpr std::uint8_t kOpMetadata = 0x0C;
inline constexpr std::uint8_t kOpMetadataIndex = 0x0D;
inline constexpr std::uint8_t kOpSummaryOffset = 0x0E;
inline constexpr std::uint8_t kOpDataEnd = 0x0F;
inline constexpr std::uint8_t kOpLastDefined = 0x0F;

}  // namespace hil::record::mcap
