// JSON for everything dppo writes or reads as JSON (nlohmann/json). The dependency-free runtime
// (runtime/policy_runtime.h) carries an export's metadata as JSON text without parsing it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace dppo {

using Json = nlohmann::ordered_json;  // keys keep the order they were added in

// Pretty-printed text with a final newline (tables, metadata); non-finite numbers are null.
inline std::string json_text(const Json& value) { return value.dump(2) + "\n"; }

}  // namespace dppo
