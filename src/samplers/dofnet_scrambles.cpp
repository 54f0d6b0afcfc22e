// dofnet's chosen scrambles (samplers/dofnet.h): for 2^m points, one Owen scramble of the
// designed matrices, XORed afresh per realization (randomize=owen-xor). Each is the realization
// seed whose scramble `scripts/scramble_choice.py --candidates 2048 --n 256,512,1024,2048` chose
// among 2048 Owen realizations of dofnet (seed 1, sets 0..2047) by exact digital-shift variance:
// no stand-in above 1.1x Owen's (in the wedge or out of it), the smooth XY / UV terms at most
// 0.75x, and the least geometric mean over the in-wedge stand-ins among those
// (docs/scramble-choice.md, where the battery's fresh trials judge them). At N = 2048 none meets
// every limit; the script's fallback, the least in-wedge mean times the excess over the limits
// (1.074: the XY-only Gaussian at 0.81x), is shipped because fresh trials no choice saw agree
// with the stand-ins there: in-wedge 0.72-0.78 of the best baseline against Owen's dofnet's
// 0.90-0.99 on four battery seeds (202, 303, 404 with 200 trials, 505 with 1000), no in-wedge
// loss (docs/battery-notes.md, "A scramble chosen exactly"). At N = 4096 (`scramble_choice.py --n 4096
// --trials 1000`, docs/scramble-choice-4096.md) the same rule on the same 2048 realizations, with
// the panel's 19 products computed for the 128 of least excess over the 2D terms' limits alone
// (the panel's 2D tables of 2^26 cells cost ~0.3 s a candidate and term) and read against exact
// Owen (`gains`): 52 of 2048 met the 2D limits, 2 met every limit, and the chosen one has 0.797x
// Owen's in-wedge mean; fresh battery trials (seeds 202, 303, 404, 1000 each) put its in-wedge
// groups at 0.64 of the best baseline against Owen's dofnet's 0.80, no loss anywhere.
// The seeds mean nothing without the matrices they were chosen on: dofnet uses them only with
// its designed tables (matrices=auto or designed).
#include <map>

#include "samplers/dofnet.h"

namespace anisamp {

namespace {

const std::map<int, uint64_t>& chosenScrambles() {
  static const std::map<int, uint64_t> seeds = {
      {8, 1330357140391518221ull},    // N = 256: in-wedge stand-ins 0.667x Owen's
      {9, 6820246740859074888ull},    // N = 512: 0.744x
      {10, 12137101930569377429ull},  // N = 1024: 0.706x
      {11, 789557045520325721ull},    // N = 2048: 0.739x (the fallback above)
      {12, 4357318609176873422ull},   // N = 4096: 0.797x (screened, above)
  };
  return seeds;
}

}  // namespace

bool chosenDofNetScramble(int m, uint64_t& seed) {
  const auto it = chosenScrambles().find(m);
  if (it == chosenScrambles().end()) return false;
  seed = it->second;
  return true;
}

std::vector<int> chosenDofNetScrambleSizes() {
  std::vector<int> sizes;
  for (const auto& entry : chosenScrambles()) sizes.push_back(entry.first);
  return sizes;
}

}  // namespace anisamp
