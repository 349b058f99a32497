#include "dem/contact/contact_batch.h"

#include <algorithm>

#include "dem/core/buffer_room.h"

namespace dem {

ContactBatch::ContactBatch(const ContactBatch& other) : relative_rotation_(other.relative_rotation_) {
  set_time_step_s(other.time_step_s());
  reserve(other.size_);
  point_columns();
  for (std::size_t f = 0; f < field_count; ++f)
    if (other.columns_.start[f]) std::copy_n(other.columns_.start[f], other.size_, columns_.start[f]);
  size_ = other.size_;
}

ContactBatch& ContactBatch::operator=(const ContactBatch& other) {
  if (this != &other) *this = ContactBatch(other);
  return *this;
}

void ContactBatch::point_columns() {
  std::size_t slot = 0;
  for (std::size_t f = 0; f < field_count; ++f)
    columns_.start[f] = !relative_rotation_ && is_relative_rotation_field(F(f)) ? nullptr
                                                                                : data_.get() + slot++ * capacity_;
}

namespace {
// The arrays' length: an odd number of 64 B lines. Arrays a power of two apart (a batch that grew
// by doubling, 512 contacts: 4 KB) fall into the same sets of the L1 cache, and a law's loop over
// its 24 arrays then evicts its own lines: the step of the reference case took 20% longer so.
std::size_t odd_lines(std::size_t contacts) {
  constexpr std::size_t per_line = 64 / sizeof(double);
  return (((contacts + per_line - 1) / per_line) | 1) * per_line;
}
}  // namespace

void ContactBatch::reserve(std::size_t contacts) {
  if (contacts <= capacity_) return;
  contacts = odd_lines(contacts);
  const std::size_t fields = held_fields();
  std::unique_ptr<double[]> grown(new double[contacts * fields]);
  for (std::size_t f = 0; f < fields; ++f)
    std::copy_n(data_.get() + f * capacity_, size_, grown.get() + f * contacts);
  data_ = std::move(grown);
  capacity_ = contacts;
  point_columns();
}

void ContactBatch::clear_and_fit(std::size_t contacts) {
  size_ = 0;
  if (!needs_refit(capacity_, contacts)) return;
  data_.reset();
  capacity_ = 0;
  point_columns();
  reserve(contacts);
}

void ContactBatch::set_relative_rotation(bool held) {
  if (held == relative_rotation_) return;
  relative_rotation_ = held;
  size_ = capacity_ = 0;
  data_.reset();
  point_columns();
}

void ContactBatch::clear_results() {
  for (std::size_t f = static_cast<std::size_t>(F::normal_force_N); f < field_count; ++f)
    if (columns_.start[f]) std::fill_n(columns_.start[f], size_, 0.0);
}

}  // namespace dem
