// The objective at a turned pose (evoreg_turned_pose): the turned
// footprint (kernels/turned.h) is a masked footprint over its box, so its
// error is footprint_sums()' masked sums at the box's corner (as
// turned_sums() makes them, from the rows' spans) and Error::error() on
// them; the pixels outside the scene are the box mask's ones outside it.
// The turned template is made into a room of its own, with its spans and
// its own sums, and kept there for the next evaluation of the same
// template, size and angle (a descent over positions asks for it again
// and again).
#ifndef EVOREG_TURNED_OBJECTIVE_H
#define EVOREG_TURNED_OBJECTIVE_H

#include <stddef.h>
#include <stdint.h>

#include "error.h"
#include "objective.h"
#include "../common/image_view.h"
#include "../common/numeric.h"
#include "../kernels/turned.h"

namespace evoreg {

// An angle in degrees as Q16.16 degrees, the one form the trigonometry
// reads (common/angle.h): the fixed build's raw value, the float build's
// rounded to the nearest 2^-16 (halves away from zero), so that both
// builds turn a footprint alike.
int32_t angle_q16(real degrees);
// Q16.16 degrees back in the API's numbers and the library's (exact in
// both builds).
evoreg_real angle_to_api(int32_t q16);
inline real angle_to_real(int32_t q16) { return real_from_api(angle_to_api(q16)); }

// Bytes of a room for one turned footprint up to fw_max x fh_max: its
// record (kTurnedRecordBytes), its pixels and mask over the largest box
// (the turned rectangle's box is at most (fw + fh)^2 / 2 pixels, plus its
// rounded rim), and its rows' spans (at most fw + fh + 4 rows):
// EVOREG_TURNED_BYTES.
size_t turned_room_bytes(int32_t fw_max, int32_t fh_max);
constexpr size_t kTurnedRecordBytes = 128;

// A footprint's diagonal in pixels, rounded up: the turn of 360 / pi over
// it (degrees) moves its rim about a pixel.
int32_t diagonal_of(Footprint f);
// That turn, 360 / pi over the diagonal, in degrees: the angle's step at a
// footprint (the methods', the polish's, the verdict's).
real rim_turn(Footprint f);

// The last few turned templates made, each in a slot of its own: a
// descent's step asks for nine (three sizes, three angles) and the next
// step for most of them again. The least recently used slot is made anew.
// While the starts are polished the room borrows the turned search's
// scratch for more slots (lend()): the polish's descent asks for thirteen
// sizes at an angle in turn.
class TurnedRoom {
public:
    struct Slot {
        const uint8_t *tmpl;  // what it holds: template, size, angle (fw 0: nothing)
        uint8_t *bytes;
        size_t capacity;      // bytes at `bytes`
        uint64_t used;        // when last asked for
        int32_t fw, fh, angle;
        TurnedFootprint made;  // its box, pixels and mask, spans, totals
    };
    // count slots: the first with first_bytes of pixels, the others with
    // other_bytes each, after it.
    void set(Slot *slots, uint8_t *bytes, size_t first_bytes, size_t other_bytes, uint32_t count);
    // The bytes a slot needs for a turned footprint of box b: its pixels
    // and mask, then (8-byte aligned) its rows' spans.
    static size_t need(const TurnedBox &b);
    // The template (with its mask, nullptr: none) turned onto a fw x fh
    // footprint by angle (Q16.16 degrees): its box, the box's pixels then
    // mask (turned_resample()), its spans and totals, valid until as many
    // other turned templates as there are slots are asked for; nullptr if
    // no slot is large enough. The least recently used slot that holds it
    // is made anew.
    const TurnedFootprint *get(const ImageView &tmpl, const ImageView *mask, int32_t fw, int32_t fh,
                               int32_t angle);

    // Scratch lent to the room for a while (16-byte aligned): as many more
    // slots as fit, each with slot_bytes (0: the other slots' bytes), their
    // records there too. A polish's descent over positions and sizes asks
    // for 13 sizes at an angle in turn, which the least recently used of 9
    // slots would all make anew at the next step. More than kWays lent
    // slots are sets of kWays, a template's set chosen by its template,
    // size and angle, so that a lookup reads the room's own slots and one
    // set (the turned search lends its scratch for hundreds of small
    // templates); one is made in its set's least recently used slot, or in
    // the room's own if too large for it. give_back() returns to the
    // room's own slots (as they are then); no pointer get() returned may
    // be held across either.
    static constexpr uint32_t kWays = 16;
    void lend(uint8_t *scratch, size_t bytes, size_t slot_bytes = 0);
    void give_back();

private:
    // The slots a template may be in and be made in: the room's own [0,
    // own) and its set [first, end) (every slot: own = first = end =
    // count_).
    struct Range {
        uint32_t own, first, end;
    };
    Range range_of(const uint8_t *tmpl, int32_t fw, int32_t fh, int32_t angle) const;
    Slot *oldest(const Range &r, size_t bytes);
    Slot *slots_ = nullptr;
    uint32_t count_ = 0;
    uint64_t clock_ = 0;
    Slot *own_ = nullptr;  // the room's own slots while scratch is lent
    uint32_t own_count_ = 0;
};

// The objective of the fw x fh footprint at corner (x, y) turned by angle:
// fw, fh as given, n_in and n_out the turned footprint's counting pixels.
// terms: the run's (the error reads the sums alone, which for a turned
// footprint are always the masked ones).
Evaluation turned_error(const ImageView &scene, const ImageView &tmpl, const ImageView *mask,
                        int32_t fw, int32_t fh, int32_t x, int32_t y, int32_t angle,
                        const ErrorTerms &terms, TurnedRoom &room);
// turned_error()'s errors at the nine corners x - 1 .. x + 1, y - 1 .. y + 1
// (in rows) into out[9], the footprint turned once; false if the room
// could not hold it. For where turned_sums_around() has a kernel of its
// own (kNineAtOnce): elsewhere its nine sums on the stack buy nothing.
bool turned_errors_around(const ImageView &scene, const ImageView &tmpl, const ImageView *mask,
                          int32_t fw, int32_t fh, int32_t x, int32_t y, int32_t angle,
                          const ErrorTerms &terms, TurnedRoom &room, value *out);

}  // namespace evoreg

#endif
