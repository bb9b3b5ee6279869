// The one allocator: a bump pointer over the caller's workspace.
//
// Layout of a workspace, in the order the library carves it:
//
//   [ slack to the first 16-byte boundary                    ]  <= 15 bytes
//   [ the registration's state (EVOREG_STATE_BYTES)          ]  rounded to 16
//   [ footprint cache: cache_slots slot records (16 B each)  ]  rounded to 16
//   [ slot 0 pixels: fw_max * fh_max bytes                   ]  rounded to 16
//   [ ...                                                    ]
//   [ slot N-1 pixels                                        ]
//   [ method scratch: simplex: the coarse scene and template  ]  each rounded to 16
//   [   genetic: two populations and a rank order; swarm: the particles ]
//
// EVOREG_WORKSPACE_SIZE() in evoreg.h adds up the same terms; a test checks
// that it and evoreg_workspace_size() agree with what is actually carved.
// Nothing is freed: the workspace lives for one call.
#ifndef EVOREG_WORKSPACE_H
#define EVOREG_WORKSPACE_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

constexpr size_t kAlign = 16;

constexpr size_t round_up(size_t n) { return (n + (kAlign - 1)) & ~(kAlign - 1); }

// n * m bytes rounded up, or SIZE_MAX if that overflows size_t.
constexpr size_t checked_area(size_t n, size_t m) {
    return (m != 0 && n > (SIZE_MAX - kAlign) / m) ? SIZE_MAX : round_up(n * m);
}

// a + b, or SIZE_MAX if that overflows.
constexpr size_t add_sizes(size_t a, size_t b) { return a > SIZE_MAX - b ? SIZE_MAX : a + b; }

class Arena {
public:
    Arena(void *base, size_t size) : next_(0), size_(0), base_(nullptr) {
        const uintptr_t p = reinterpret_cast<uintptr_t>(base);
        const size_t slack = static_cast<size_t>((kAlign - p % kAlign) % kAlign);
        if (base != nullptr && size >= slack) {
            base_ = static_cast<unsigned char *>(base) + slack;
            size_ = size - slack;
        }
    }

    // n bytes aligned to kAlign, or nullptr when the workspace is spent.
    void *take(size_t n) {
        const size_t rounded = n > SIZE_MAX - kAlign ? SIZE_MAX : round_up(n);
        if (base_ == nullptr || rounded > size_ - next_) return nullptr;
        void *p = base_ + next_;
        next_ += rounded;
        return p;
    }

    size_t remaining() const { return size_ - next_; }
    // Bytes taken so far, and the address of an offset among them.
    size_t used() const { return next_; }
    void *at(size_t offset) const { return base_ + offset; }

    template <typename T>
    T *take_array(size_t count) {
        return static_cast<T *>(take_items(count, sizeof(T)));
    }

private:
    // take() of count items of `size` bytes; nullptr if the product
    // overflows. Out of line: two dozen callers, none in a loop.
    __attribute__((noinline)) void *take_items(size_t count, size_t size) {
        size_t n;
        return __builtin_mul_overflow(count, size, &n) ? nullptr : take(n);
    }

    size_t next_;
    size_t size_;
    unsigned char *base_;
};

// The tag of the one placement new below: the registration's state is
// constructed in the workspace (Registration::place), and <new> is not
// among the headers the library includes.
struct Placement {};

}  // namespace evoreg

// Always inlined, so that no operator new is ever a symbol of the archive.
__attribute__((always_inline)) inline void *operator new(size_t, void *room,
                                                         evoreg::Placement) noexcept {
    return room;
}

#endif
