#pragma once
// One arena for everything the runtime reserves (after TensorFlow Lite Micro's): a caller-owned block
// carved front to back by allocate(), with a record of what each part took. The same code runs without
// a block (Arena::planning()) to count the bytes a layout needs, so a plan and the real carving cannot
// disagree. Nothing here touches the heap or throws.
#include <cstddef>
#include <cstdint>

namespace tdgr {

constexpr std::size_t kArenaAlignment = 64;  // the arena's base, and the largest alignment handed out

struct ArenaRecord {
  const char* tag = "";    // a static string naming the part ("activations", "latency samples", ...)
  std::size_t offset = 0;  // from the arena's base
  std::size_t bytes = 0;   // requested (padding before it not included)
};

class Arena {
 public:
  static constexpr int kMaxRecords = 16;

  Arena() = default;
  // Carves `capacity` bytes at `base` (which must be kArenaAlignment-aligned; see valid()).
  Arena(void* base, std::size_t capacity) : base_(static_cast<unsigned char*>(base)), capacity_(capacity) {}
  // An arena without memory that only counts: allocate() returns nullptr but records the layout.
  static Arena planning() {
    Arena a;
    a.planning_ = true;
    a.capacity_ = static_cast<std::size_t>(-1) / 2;
    return a;
  }

  bool valid() const {
    return planning_ || (base_ && reinterpret_cast<std::uintptr_t>(base_) % kArenaAlignment == 0);
  }

  // `bytes` at a multiple of `align` (a power of two <= kArenaAlignment). nullptr when it does not fit,
  // and failed() becomes true; in a planning arena always nullptr, with the layout recorded.
  void* allocate(std::size_t bytes, std::size_t align, const char* tag) {
    if (align == 0 || align > kArenaAlignment || (align & (align - 1)) != 0 || !valid()) {
      failed_ = true;
      return nullptr;
    }
    const std::size_t offset = (used_ + align - 1) & ~(align - 1);
    if (offset > capacity_ || bytes > capacity_ - offset) {
      failed_ = true;
      return nullptr;
    }
    used_ = offset + bytes;
    if (used_ > high_water_) high_water_ = used_;
    if (records_ < kMaxRecords) record_[records_++] = ArenaRecord{tag, offset, bytes};
    return planning_ ? nullptr : base_ + offset;
  }
  template <class T>
  T* allocate_array(std::size_t n, const char* tag, std::size_t align = alignof(T)) {
    return static_cast<T*>(allocate(n * sizeof(T), align < alignof(T) ? alignof(T) : align, tag));
  }

  std::size_t capacity() const { return planning_ ? 0 : capacity_; }
  std::size_t used() const { return used_; }
  std::size_t high_water() const { return high_water_; }
  bool failed() const { return failed_; }
  bool planning_only() const { return planning_; }
  int record_count() const { return records_; }
  const ArenaRecord& record(int i) const { return record_[i]; }
  unsigned char* base() const { return base_; }

 private:
  unsigned char* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
  std::size_t high_water_ = 0;
  bool planning_ = false;
  bool failed_ = false;
  int records_ = 0;
  ArenaRecord record_[kMaxRecords];
};

}  // namespace tdgr
