#include "dem/contact/contact_batch.h"

#include <algorithm>

namespace dem {

ContactBatch::ContactBatch(const ContactBatch& other) : time_step_s(other.time_step_s) {
  reserve(other.size_);
  for (std::size_t f = 0; f < field_count; ++f)
    std::copy_n(other[F(f)], other.size_, (*this)[F(f)]);
  size_ = other.size_;
}

ContactBatch& ContactBatch::operator=(const ContactBatch& other) {
  if (this != &other) *this = ContactBatch(other);
  return *this;
}

void ContactBatch::reserve(std::size_t contacts) {
  if (contacts <= capacity_) return;
  std::unique_ptr<double[]> grown(new double[contacts * field_count]);
  for (std::size_t f = 0; f < field_count; ++f)
    std::copy_n(data_.get() + f * capacity_, size_, grown.get() + f * contacts);
  data_ = std::move(grown);
  capacity_ = contacts;
}

void ContactBatch::clear_and_fit(std::size_t contacts) {
  size_ = 0;
  if (capacity_ >= contacts && 4 * capacity_ <= 5 * contacts) return;
  data_.reset();
  capacity_ = 0;
  reserve(contacts);
}

void ContactBatch::clear_results() {
  for (std::size_t f = static_cast<std::size_t>(F::normal_force_N); f < field_count; ++f)
    std::fill_n((*this)[F(f)], size_, 0.0);
}

}  // namespace dem
