// dofseq: a progressive (nested) 4D base-2 digital sequence for depth of field: every
// power-of-two prefix is a net designed at its own size, so a renderer can cut the table at any
// 2^k (as it cuts Owen-scrambled Sobol' or PMJ02), and the prefixes never change as it grows.
//
// Why not a nested dofnet: dofnet's nets (dofnet.h) cannot be nested. From every shipped
// designed table the one-step extension's parity conditions on the new column contradict each
// other (net_extension.h). And a (0,2)-sequence shared by two pairs, e.g. XY and XU, forces the
// third pair (YU) onto a curve: the generator matrices of a digital (0,2)-sequence in base 2 are
// (L1 W, L2 P W), P the Pascal matrix, L lower and W upper triangular and invertible (with
// x = I: C = L P, which tests/test_net_design.cpp checks over all 4 x 4 matrices), and P^2 = I
// over GF(2). So a nested table keeps (0,2)-sequences on two disjoint pairs at most.
//
// Left factors L change no Owen-scrambled variance (they map elementary intervals onto
// elementary intervals at every level) and a common right factor W only reorders each prefix,
// so up to them the two forms are
//   sobol-xy       (x, y, u, v) = (I, P, U1, U2): Sobol's XY ((0,2) at every prefix, in-focus
//                  terms see exactly Sobol'), u and v designed;
//   defocus-pairs  (x, y, u, v) = (I, U1, P, P U1): XU and YV (0,2) at every prefix;
// with upper unitriangular U1, U2: column c of each (its rows above the diagonal) is the only
// choice made when the sequence grows from 2^c to 2^(c+1) points. anisamp design-seq
// (evaluation/dofseq_design.h) chooses the columns by exact variance.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "samplers/digital_net.h"

namespace anisamp {

enum class DofSequenceForm { SobolXY, DefocusPairs };

struct DofSequence {
  DofSequenceForm form = DofSequenceForm::SobolXY;
  // columns[i][c]: column c of U_(i+1) above the diagonal, a c-bit mask over rows 0..c-1 (so
  // columns[i][0] = 0); two lists for sobol-xy, one for defocus-pairs, all of one size: the
  // largest m the sequence has.
  std::vector<std::vector<uint32_t>> columns;
  int maxLog2() const { return columns.empty() ? 0 : int(columns[0].size()); }
};

// The number of designed matrices of a form (2 for sobol-xy, 1 for defocus-pairs).
int dofSequenceMatrixCount(DofSequenceForm form);
// "sobol-xy" / "defocus-pairs"; InputError naming key `form` otherwise.
DofSequenceForm parseDofSequenceForm(const std::string& name);
const char* dofSequenceFormName(DofSequenceForm form);

// The generator matrices (digital_net.h rows) of the first 2^m points, m <= seq.maxLog2().
GeneratorMatrices dofSequenceMatrices(const DofSequence& seq, int m);

// Owen-scrambled Sobol' in this form: sobol-xy with U1, U2 the upper factors of Sobol's third
// and fourth generator matrices (S = L U over GF(2); every leading block of S is invertible, as
// each of Sobol's 1D projections is a (0,1)-sequence), so its exact variance is Sobol's on every
// integrand (the left factor changes none). m <= 32.
DofSequence sobolDofSequence(int m);

// A design-seq report (`anisamp design-seq -o FILE.json`): its form and columns; InputError
// naming the file and the key (`form`, `columns`) otherwise.
DofSequence readDofSequenceReport(const std::string& path);

}  // namespace anisamp
