/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkLargeArray_h
#define itkLargeArray_h

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace dgi
{

/** Offers the whole 2 MB pages inside [data, data + bytes) to transparent huge pages, for a
 * large buffer allocated but not yet written (see LargeArray). Advice only; a no-op elsewhere. */
void
AdviseHugePages(void * data, std::size_t bytes);

/** \class LargeArray
 * \brief A fixed-size, uninitialised array for large transient buffers (the surface lattice's
 * values, the mesh regulariser's tables), of trivially copyable elements.
 *
 * For speed: first touching a page of fresh memory costs a page fault, and on virtual
 * machines a fault can cost over 10 microseconds: a 60 MB lattice then takes 0.2 s before a
 * value is written. Buffers of 2 MB and more are therefore aligned to 2 MB and offered to the
 * kernel's transparent huge pages (madvise; where the system enables them), which fault
 * 2 MB at a time. Elements are not initialised: the owner writes every element it reads. */
template <typename T>
class LargeArray
{
  static_assert(std::is_trivially_copyable<T>::value, "LargeArray holds trivially copyable elements");

public:
  LargeArray() = default;
  explicit LargeArray(std::size_t n) { this->Allocate(n); }
  LargeArray(const LargeArray &) = delete;
  LargeArray &
  operator=(const LargeArray &) = delete;
  LargeArray(LargeArray && other) noexcept
    : m_Data(std::exchange(other.m_Data, nullptr))
    , m_Size(std::exchange(other.m_Size, 0))
  {}
  LargeArray &
  operator=(LargeArray && other) noexcept
  {
    std::swap(m_Data, other.m_Data);
    std::swap(m_Size, other.m_Size);
    return *this;
  }
  ~LargeArray() { std::free(m_Data); }

  /** Discards the contents and holds n uninitialised elements. */
  void
  Allocate(std::size_t n)
  {
    std::free(m_Data);
    m_Data = nullptr;
    m_Size = 0;
    if (n == 0)
    {
      return;
    }
    const std::size_t     bytes = n * sizeof(T);
    constexpr std::size_t huge = std::size_t{ 1 } << 21;
    void *                p = nullptr;
    if (bytes >= huge)
    {
      const std::size_t whole = (bytes + huge - 1) / huge * huge;
      p = std::aligned_alloc(huge, whole);
      if (p != nullptr)
      {
        AdviseHugePages(p, whole); // advice only: without huge pages it is ordinary memory
      }
    }
    else
    {
      p = std::malloc(bytes);
    }
    if (p == nullptr)
    {
      throw std::bad_alloc();
    }
    m_Data = static_cast<T *>(p);
    m_Size = n;
  }

  /** n elements, each set to `value`. */
  void
  Assign(std::size_t n, const T & value)
  {
    this->Allocate(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      m_Data[i] = value;
    }
  }

  T &
  operator[](std::size_t i)
  {
    return m_Data[i];
  }
  const T &
  operator[](std::size_t i) const
  {
    return m_Data[i];
  }
  T *
  data()
  {
    return m_Data;
  }
  const T *
  data() const
  {
    return m_Data;
  }
  T *
  begin()
  {
    return m_Data;
  }
  T *
  end()
  {
    return m_Data + m_Size;
  }
  const T *
  begin() const
  {
    return m_Data;
  }
  const T *
  end() const
  {
    return m_Data + m_Size;
  }
  std::size_t
  size() const
  {
    return m_Size;
  }

private:
  T *         m_Data{ nullptr };
  std::size_t m_Size{ 0 };
};

/** An allocator whose value-less construct leaves trivial elements uninitialised, so that
 * std::vector::resize on floats a transform overwrites anyway costs no zeroing pass (a
 * section's distance field: 512 x 512 floats per section of a 512^3 map). Otherwise
 * std::allocator. */
template <typename T>
class UninitialisedAllocator : public std::allocator<T>
{
public:
  template <typename U>
  struct rebind
  {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <typename U>
  UninitialisedAllocator(const UninitialisedAllocator<U> &) noexcept
  {}
  template <typename U>
  void
  construct(U * p) noexcept(std::is_nothrow_default_constructible<U>::value)
  {
    ::new (static_cast<void *>(p)) U;
  }
  template <typename U, typename... Args>
  void
  construct(U * p, Args &&... args)
  {
    ::new (static_cast<void *>(p)) U(std::forward<Args>(args)...);
  }
};

} // namespace dgi

#endif
