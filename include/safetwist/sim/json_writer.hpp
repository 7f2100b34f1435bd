#pragma once
/// \file
/// A minimal JSON writer for summaries (objects, arrays, numbers, strings, booleans).
/// Doubles are written in shortest round-trip form; non-finite numbers become null.
/// Not real-time.

#include <string>
#include <vector>

#include "safetwist/common/types.hpp"

namespace safetwist::sim {

class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  /// The key of the next value inside an object.
  JsonWriter& key(const std::string& name);
  JsonWriter& value(double v);
  JsonWriter& value(long v);
  JsonWriter& value(int v) { return value(static_cast<long>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(const std::string& v);
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  JsonWriter& value(const Vector& v);
  JsonWriter& null();
  /// The document so far, with a final newline.
  std::string str() const { return out_ + "\n"; }

 private:
  void separator();
  void close(char bracket);
  void writeString(const std::string& v);
  std::string out_;
  std::vector<bool> first_;  // one entry per open container: no element written yet
  bool after_key_ = false;
};

}  // namespace safetwist::sim
