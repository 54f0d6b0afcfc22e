// One-step extensions of a base-2 digital net (digital_net.h): matrices for 2^m points whose
// first 2^(m-1) points are exactly a given net of 2^(m-1) points. Chained, they make a nested
// (progressive) table: every power-of-two prefix is a net of its own, designed in turn.
//
// What is free: the first 2^(m-1) points use only the top-left (m-1) x (m-1) block of each
// matrix (index digit m-1 is 0, and once a 1D projection is stratified to m-1 digits its lower
// digits do not change any count of the net), so a step may choose only the border: the new
// column (digit m-1 of the index) of rows 0..m-2, and the new row m-1.
//
// Why linear algebra: a rank condition of the requirements (digital_net.h: these rows of these
// matrices are independent) whose rows all exist in the base is a statement about the new
// column. On the old columns the rows have a kernel K; they are independent over m columns iff
// every nonzero combination in K has new-column parity 1, so K has dimension <= 1 (when the base
// meets the requirements at m - 1: e.g. for a zero pair and a split a + b = m with a, b >= 1 the
// m rows have rank m - 1, one dependency) and a dependency is one parity equation. All of them
// (zero pairs, the other pairs' t, the whole net's t) make one affine system over GF(2), solved
// once: its solutions are a particular one plus the span of a kernel. The conditions that use a
// new row m-1 (a zero pair's split (m, 0)) are not linear in it and are left to
// meetsRequirements; random new rows pass them about half the time each.
//
// Measured (docs/net-design.md, "Nested tables"): for dofnet's requirements (XY, UV, XU, YV
// (0,m,2)-nets) the system is inconsistent from every shipped designed table (m = 8..15): no
// such net extends keeping all four zero pairs.
#pragma once
#include <cstdint>
#include <vector>

#include "samplers/digital_net.h"

namespace anisamp {

class NetExtensionSpace {
 public:
  // base: a net with at least m-1 rows per dimension (only its (m-1) x (m-1) blocks are read)
  // that meets req's zero pairs at m - 1; fixed dimensions take their given rows. m in 2..32.
  // Throws InputError when the base does not fit: too few rows, or a condition's rows have more
  // than one dependency on the old columns (the base misses the requirements at m - 1).
  NetExtensionSpace(const GeneratorMatrices& base, int m, const DigitalNetRequirements& req);

  // Whether the linear conditions (all but those on the new rows) have a solution at all.
  bool solvable() const { return solvable_; }
  // The bits that choose an extension: the kernel's dimension, then the new rows of the searched
  // dimensions (m bits each).
  int freeBits() const { return int(kernel_.size()) + newRowBits_; }
  int kernelBits() const { return int(kernel_.size()); }

  // The matrices for 2^m points chosen by `bits` (freeBits() of them, each 0 or 1): the base's
  // blocks kept, every linear condition met. The conditions on the new rows are the caller's to
  // check (meetsRequirements). Throws InternalError when !solvable() or bits has another size.
  GeneratorMatrices build(const std::vector<uint8_t>& bits) const;

 private:
  using Bits = std::vector<uint8_t>;
  GeneratorMatrices base_;  // cut to m-1 rows of m-1 bits; fixed dimensions whole (m rows)
  int m_ = 0;
  DigitalNetRequirements req_;
  std::vector<std::pair<int, int>> variables_;  // (dimension, row) of each new-column bit searched
  std::vector<int> searched_;                   // dimensions whose new rows are free
  int newRowBits_ = 0;
  bool solvable_ = false;
  Bits particular_;           // one solution over variables_
  std::vector<Bits> kernel_;  // a basis of the homogeneous solutions
};

// A random extension of `base` meeting all of `req` at m (NetExtensionSpace with random bits, up
// to `attempts` draws), deterministic in seed. Throws InputError when the linear system has no
// solution or no draw's new rows meet the rest (the message says which).
GeneratorMatrices extendDigitalNet(const GeneratorMatrices& base, int m, const DigitalNetRequirements& req,
                                   uint64_t seed, int attempts = 4096);

}  // namespace anisamp
