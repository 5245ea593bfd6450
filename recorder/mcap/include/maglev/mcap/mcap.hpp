#pragma once
// MCAP container files (https://mcap.dev/spec): writer, reader, scan and recovery.

#include "maglev/mcap/crc32.hpp"     // IWYU pragma: export
#include "maglev/mcap/reader.hpp"    // IWYU pragma: export
#include "maglev/mcap/recovery.hpp"  // IWYU pragma: export
#include "maglev/mcap/types.hpp"     // IWYU pragma: export
#include "maglev/mcap/writer.hpp"    // IWYU pragma: export
