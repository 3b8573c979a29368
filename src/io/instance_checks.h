// What the CSV and JSON readers share: metadata keys, and the checks that need the whole
// instance, reported at the place in the file the problem comes from.
#pragma once

#include <tdoa/errors.h>
#include <tdoa/instance.h>
#include <tdoa/instance_io.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace tdoa::io {

// Where the parts of an instance came from in its file.
class InstanceLocator {
 public:
  virtual ~InstanceLocator() = default;
  virtual InputLocation file() const = 0;
  virtual InputLocation metadata(const std::string& key) const = 0;  // file() if not given
  virtual InputLocation receiver(int i) const = 0;                   // the receiver's name
  virtual InputLocation signal(int j) const = 0;                     // the signal's label
  virtual InputLocation entry(int i, int j) const = 0;               // time of signal j at i
};

// Everything at the level of the file: for instances not read from one.
class FileLocator final : public InstanceLocator {
 public:
  explicit FileLocator(std::string file) : file_{std::move(file)} {}
  InputLocation file() const override { return file_; }
  InputLocation metadata(const std::string&) const override { return file_; }
  InputLocation receiver(int) const override { return file_; }
  InputLocation signal(int) const override { return file_; }
  InputLocation entry(int, int) const override { return file_; }

 private:
  InputLocation file_;
};

// The metadata keys, in the order the writers emit them.
const std::vector<std::string>& metadata_keys();

// Applies `key: value` pairs to an instance and remembers where each came from.
class MetadataReader {
 public:
  explicit MetadataReader(Instance* instance) : instance_(instance) {}

  // Throws InputError at `where`: unknown key (with a suggestion for typos), repeated key, or a
  // value that is not valid for the key.
  void apply(std::string_view key, std::string_view value, const InputLocation& where);

  // Where `key` was given, if it was.
  const InputLocation* location(const std::string& key) const;

 private:
  Instance* instance_;
  std::map<std::string, InputLocation> seen_;
};

// Checks the instance as a whole (see validate_instance in tdoa/instance_io.h).
void check_instance(const Instance& instance, const InstanceLocator& where,
                    const InstanceRequirements& requirements = {});

}  // namespace tdoa::io
