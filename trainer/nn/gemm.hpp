#pragma once
// dst (+)= lhs * rhs, Eigen's own product kernel with its packing buffers kept between calls.
//
// Eigen packs a product's operands into two blocks (kc x mc and kc x nc numbers) on the stack when they
// fit EIGEN_STACK_ALLOCATION_LIMIT (128 KB) and on the heap otherwise, so every large product allocates
// and frees up to a few MB: the paper U-net's training step made 330 heap calls, a denoising evaluation
// 224 (bench/bench_unet.cpp's heap columns). Here the blocks come from a buffer of the calling thread,
// grown when a larger product needs it and kept: after the first step of a net, no product allocates.
//
// The arithmetic is Eigen's to the bit: the same dispatch as Eigen 3.4's GemmProduct (the coefficient-based
// product below EIGEN_GEMM_TO_COEFFBASED_THRESHOLD, matrix-vector products for a one-row or one-column
// result, the blocked kernel otherwise), the same blocking sizes (gemm_blocking_space's constructor
// computes them) and the same kernel (general_matrix_matrix_product::run); only where the packed blocks
// live differs. tests/trainer/test_gemm.cpp holds it against `dst.noalias() (+)= lhs * rhs` over shapes,
// storage orders, transposes and blocks. This uses Eigen's internal API (Debian's Eigen 3.4 is pinned by
// the build's version check); a future Eigen that changed it fails that test or the build.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace tdgr::nn {

enum class Accumulate { No, Yes };  // dst = lhs * rhs, or dst += lhs * rhs

namespace detail {

// The calling thread's packing buffers for the product kernel, grown on demand, freed at thread exit.
template <class Scalar>
struct GemmBuffers {
  struct Free {
    void operator()(Scalar* p) const { Eigen::internal::aligned_free(p); }
  };
  std::unique_ptr<Scalar, Free> a, b;
  std::size_t a_size = 0, b_size = 0;

  static Scalar* grow(std::unique_ptr<Scalar, Free>& buf, std::size_t& size, std::size_t need) {
    if (need > size) {
      buf.reset();  // freed before the larger one is taken: the peak is the new size, not both
      buf.reset(static_cast<Scalar*>(Eigen::internal::aligned_malloc(need * sizeof(Scalar))));
      size = need;
    }
    return buf.get();
  }
  static GemmBuffers& of_this_thread() {
    thread_local GemmBuffers buffers;
    return buffers;
  }
};

// Eigen's blocking for a product into a DstOrder result, pointed at the thread's buffers.
template <int DstOrder, class Scalar>
class BufferedBlocking : public Eigen::internal::gemm_blocking_space<DstOrder, Scalar, Scalar, Eigen::Dynamic,
                                                                     Eigen::Dynamic, Eigen::Dynamic> {
  using Base = Eigen::internal::gemm_blocking_space<DstOrder, Scalar, Scalar, Eigen::Dynamic, Eigen::Dynamic,
                                                    Eigen::Dynamic>;

 public:
  BufferedBlocking(Eigen::Index rows, Eigen::Index cols, Eigen::Index depth)
      : Base(rows, cols, depth, 1, true) {
    GemmBuffers<Scalar>& g = GemmBuffers<Scalar>::of_this_thread();
    const std::size_t kc = static_cast<std::size_t>(this->m_kc);
    this->m_blockA = GemmBuffers<Scalar>::grow(g.a, g.a_size, kc * static_cast<std::size_t>(this->m_mc));
    this->m_blockB = GemmBuffers<Scalar>::grow(g.b, g.b_size, kc * static_cast<std::size_t>(this->m_nc));
  }
  // The base's destructor frees its blocks: these are the thread's, so it must not.
  ~BufferedBlocking() {
    this->m_blockA = nullptr;
    this->m_blockB = nullptr;
  }
  BufferedBlocking(const BufferedBlocking&) = delete;
  BufferedBlocking& operator=(const BufferedBlocking&) = delete;
};

}  // namespace detail

// dst (+)= lhs * rhs for real operands of one scalar type with direct access (matrices, blocks of them,
// their transposes); dst already has its final shape (otherwise Eigen's own expression runs, which
// resizes a matrix).
template <class Dst, class Lhs, class Rhs>
void product_into(Dst&& dst, const Lhs& a_lhs, const Rhs& a_rhs, Accumulate acc) {
  using namespace Eigen;
  using Index = Eigen::Index;
  const Index m = a_lhs.rows(), n = a_rhs.cols(), k = a_lhs.cols();
  // Eigen's GemmProduct dispatch (generic_product_impl<..., GemmProduct>::evalTo / addTo / scaleAndAddTo):
  // small products coefficient by coefficient, vector results by GEMV; none of them touch the heap.
  if (dst.rows() != m || dst.cols() != n || k + m + n < EIGEN_GEMM_TO_COEFFBASED_THRESHOLD || m <= 1 ||
      n <= 1 || k == 0) {
    if (acc == Accumulate::Yes)
      dst.noalias() += a_lhs * a_rhs;
    else
      dst.noalias() = a_lhs * a_rhs;
    return;
  }
  if (acc == Accumulate::No) dst.setZero();
  using LhsTraits = internal::blas_traits<Lhs>;
  using RhsTraits = internal::blas_traits<Rhs>;
  using ActualLhs = typename LhsTraits::DirectLinearAccessType;
  using ActualRhs = typename RhsTraits::DirectLinearAccessType;
  using LhsClean = typename internal::remove_all<ActualLhs>::type;
  using RhsClean = typename internal::remove_all<ActualRhs>::type;
  using DstClean = typename internal::remove_all<Dst>::type;
  using Scalar = typename DstClean::Scalar;
  static_assert(
      std::is_same<typename Lhs::Scalar, Scalar>::value && std::is_same<typename Rhs::Scalar, Scalar>::value,
      "one scalar type");
  static_assert(!LhsTraits::NeedToConjugate && !RhsTraits::NeedToConjugate, "real operands only");
  typename internal::add_const_on_value_type<ActualLhs>::type lhs = LhsTraits::extract(a_lhs);
  typename internal::add_const_on_value_type<ActualRhs>::type rhs = RhsTraits::extract(a_rhs);
  const Scalar alpha = internal::combine_scalar_factors(Scalar(1), a_lhs, a_rhs);
  constexpr int kDstOrder = (DstClean::Flags & RowMajorBit) ? RowMajor : ColMajor;
  detail::BufferedBlocking<kDstOrder, Scalar> blocking(m, n, k);
  internal::general_matrix_matrix_product<
      Index, Scalar, (LhsClean::Flags & RowMajorBit) ? RowMajor : ColMajor, false, Scalar,
      (RhsClean::Flags & RowMajorBit) ? RowMajor : ColMajor, false, kDstOrder,
      DstClean::InnerStrideAtCompileTime>::run(m, n, k, &lhs.coeffRef(0, 0), lhs.outerStride(),
                                               &rhs.coeffRef(0, 0), rhs.outerStride(), &dst.coeffRef(0, 0),
                                               dst.innerStride(), dst.outerStride(), alpha, blocking,
                                               nullptr);
}

}  // namespace tdgr::nn
