// A hash table from cell keys (cellKey) to small values, in one flat array with linear probing:
// a run looks cells up millions of times (half a million candidates thinned twice, nine cells per
// density query), where std::unordered_map follows a node pointer for each. ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace reflection_classifier {

template <typename Value>
class CellTable {
 public:
  // `expected`: about how many keys will be inserted (the table grows past it as needed).
  explicit CellTable(size_t expected = 0) { rehash(capacityFor(expected)); }

  // The value of `key`, value-initialised when it is new.
  Value& operator[](uint64_t key) {
    if ((size_ + 1) * kMaxLoadDenominator > slots_.size() * kMaxLoadNumerator)
      rehash(slots_.size() * 2);
    Slot& slot = probe(key);
    if (!slot.used) {
      slot = Slot{key, Value(), true};
      ++size_;
    }
    return slot.value;
  }
  // nullptr when `key` was never inserted.
  const Value* find(uint64_t key) const {
    for (size_t i = mix(key) & mask_;; i = (i + 1) & mask_) {
      const Slot& slot = slots_[i];
      if (!slot.used) return nullptr;
      if (slot.key == key) return &slot.value;
    }
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // visit(key, value) for every entry, in no particular order.
  template <typename Visit>
  void forEach(Visit&& visit) const {
    for (const Slot& slot : slots_)
      if (slot.used) visit(slot.key, slot.value);
  }

 private:
  struct Slot {
    uint64_t key = 0;
    Value value = Value();
    bool used = false;
  };
  // At most three quarters full: linear probing stays a step or two per lookup.
  static constexpr size_t kMaxLoadNumerator = 3, kMaxLoadDenominator = 4;
  static constexpr size_t kMinCapacity = 64;

  static size_t capacityFor(size_t expected) {
    size_t capacity = kMinCapacity;
    while (capacity * kMaxLoadNumerator < expected * kMaxLoadDenominator) capacity *= 2;
    return capacity;
  }
  // Neighbouring cells differ in a few low bits of each half of the key: the finaliser of
  // splitmix64 spreads them over the whole word.
  static size_t mix(uint64_t key) {
    key ^= key >> 30;
    key *= 0xbf58476d1ce4e5b9ULL;
    key ^= key >> 27;
    key *= 0x94d049bb133111ebULL;
    key ^= key >> 31;
    return static_cast<size_t>(key);
  }
  Slot& probe(uint64_t key) {
    for (size_t i = mix(key) & mask_;; i = (i + 1) & mask_) {
      Slot& slot = slots_[i];
      if (!slot.used || slot.key == key) return slot;
    }
  }
  void rehash(size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot());
    mask_ = capacity - 1;
    for (Slot& slot : old)
      if (slot.used) probe(slot.key) = std::move(slot);
  }

  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

}  // namespace reflection_classifier
