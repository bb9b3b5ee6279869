// Work charged to a run before it is done, bought kMeterChunk units at a
// time (so that a walk is charged at most kMeterChunk - 1 units for work
// it did not do, and calls the run once a chunk rather than once a
// pose): the exhaustive's proofs, unturned (certify.h) and turned
// (turned_proof.h).
#ifndef EVOREG_CHARGE_METER_H
#define EVOREG_CHARGE_METER_H

#include <stdint.h>

#include "../optim/optimiser.h"

namespace evoreg {

constexpr uint64_t kMeterChunk = 4096;

class ChargeMeter {
public:
    explicit ChargeMeter(Run &run) : run_(run) {}

    // Charges units of work before it is done: false if the run refused
    // (its stop reason set) or the limit would be passed.
    bool spend(uint64_t units) {
        if (units <= credit_) {
            credit_ -= units;
            return true;
        }
        return buy(units);
    }
    // Stops buying once `units` are bought (0: no limit).
    void set_limit(uint64_t units) { limit_ = units; }
    bool limit_reached() const { return limit_reached_; }
    // Bought units so far.
    uint64_t bought() const { return bought_; }

private:
    bool buy(uint64_t units) {
        const uint64_t need = units - credit_;
        const uint64_t chunk = need > kMeterChunk ? need : kMeterChunk;
        if (limit_ != 0 && (chunk > limit_ || bought_ > limit_ - chunk)) {
            limit_reached_ = true;
            return false;
        }
        if (!run_.charge(chunk)) return false;
        bought_ += chunk;
        credit_ = chunk - need;
        return true;
    }

    Run &run_;
    uint64_t credit_ = 0, bought_ = 0, limit_ = 0;
    bool limit_reached_ = false;
};

}  // namespace evoreg

#endif
