//! The monitor's state as portable bytes (little-endian), so that a
//! saved simulation continues with its window and alarms bit for bit
//! (an FMU's serialized state).
//!
//! The layout: the magic `RBMN`, the window and the ring's capacity `R`
//! and the probe capacity `C` (`u32` each); then every field in the order
//! of [`fields`]; then the `R` ring slots, the kept ones first. The
//! window's sums are not stored: they are the ring's, summed again.

use super::alarm::Relay;
use super::{Monitor, MonitorError, Point, ProbeSums, Record};

const MAGIC: [u8; 4] = *b"RBMN";

/// Reads or writes each field in turn.
trait Codec {
    fn f64(&mut self, v: &mut f64);
    fn f32(&mut self, v: &mut f32);
    fn u16(&mut self, v: &mut u16);
    fn u32(&mut self, v: &mut u32);
    fn bool(&mut self, v: &mut bool);
}

/// Writes into a slice.
struct Writer<'a> {
    out: &'a mut [u8],
    at: usize,
}

impl Writer<'_> {
    fn put(&mut self, b: &[u8]) {
        self.out[self.at..self.at + b.len()].copy_from_slice(b);
        self.at += b.len();
    }
}

impl Codec for Writer<'_> {
    fn f64(&mut self, v: &mut f64) {
        self.put(&v.to_le_bytes());
    }
    fn f32(&mut self, v: &mut f32) {
        self.put(&v.to_le_bytes());
    }
    fn u16(&mut self, v: &mut u16) {
        self.put(&v.to_le_bytes());
    }
    fn u32(&mut self, v: &mut u32) {
        self.put(&v.to_le_bytes());
    }
    fn bool(&mut self, v: &mut bool) {
        self.put(&[*v as u8]);
    }
}

/// Reads from a slice; `bad` notes a value that is not finite or not a
/// Boolean.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    bad: bool,
}

impl Reader<'_> {
    fn take<const K: usize>(&mut self) -> [u8; K] {
        let mut b = [0; K];
        b.copy_from_slice(&self.bytes[self.at..self.at + K]);
        self.at += K;
        b
    }
}

impl Codec for Reader<'_> {
    fn f64(&mut self, v: &mut f64) {
        *v = f64::from_le_bytes(self.take());
        // (the extremes of an empty revolution are infinite)
        self.bad |= v.is_nan();
    }
    fn f32(&mut self, v: &mut f32) {
        *v = f32::from_le_bytes(self.take());
        self.bad |= v.is_nan();
    }
    fn u16(&mut self, v: &mut u16) {
        *v = u16::from_le_bytes(self.take());
    }
    fn u32(&mut self, v: &mut u32) {
        *v = u32::from_le_bytes(self.take());
    }
    fn bool(&mut self, v: &mut bool) {
        let [b] = self.take();
        self.bad |= b > 1;
        *v = b == 1;
    }
}

/// Counts bytes.
struct Counter(usize);

impl Codec for Counter {
    fn f64(&mut self, _: &mut f64) {
        self.0 += 8;
    }
    fn f32(&mut self, _: &mut f32) {
        self.0 += 4;
    }
    fn u16(&mut self, _: &mut u16) {
        self.0 += 2;
    }
    fn u32(&mut self, _: &mut u32) {
        self.0 += 4;
    }
    fn bool(&mut self, _: &mut bool) {
        self.0 += 1;
    }
}

/// A value of a record's type.
trait Number: Copy {
    fn visit(k: &mut impl Codec, v: &mut Self);
}

impl Number for f64 {
    fn visit(k: &mut impl Codec, v: &mut Self) {
        k.f64(v);
    }
}

impl Number for f32 {
    fn visit(k: &mut impl Codec, v: &mut Self) {
        k.f32(v);
    }
}

fn record<T: Number, const C: usize>(k: &mut impl Codec, r: &mut Record<T, C>) {
    k.f64(&mut r.duration);
    for p in &mut r.probes {
        let ProbeSums { terms, max, min, smax } = p;
        for v in terms.iter_mut().flatten().chain(max.iter_mut()).chain(min.iter_mut()) {
            T::visit(k, v);
        }
        T::visit(k, smax);
    }
    for v in r.journals.iter_mut().flatten().chain(r.contact.iter_mut()).chain(r.lift.iter_mut()) {
        T::visit(k, v);
    }
    for v in &mut r.impacts {
        k.u16(v);
    }
}

fn point<const C: usize>(k: &mut impl Codec, p: &mut Point<C>) {
    let Point { probes, journals, contacts, lifted, basis } = p;
    for v in probes.iter_mut().flatten().chain(journals.iter_mut().flatten()) {
        k.f64(v);
    }
    for v in contacts.iter_mut().chain(lifted.iter_mut()).chain(basis.iter_mut()) {
        k.f64(v);
    }
}

/// Every field but the ring's slots, in the byte form's order.
fn fields<const C: usize, const R: usize>(
    k: &mut impl Codec,
    m: &mut Monitor<C, R>,
    kept: &mut u32,
    has_last: &mut bool,
) {
    k.u32(kept);
    k.bool(has_last);
    k.f64(&mut m.angle);
    let mut last = m.last.unwrap_or(Point::EMPTY);
    point(k, &mut last);
    if *has_last {
        m.last = Some(last);
    }
    record(k, &mut m.present);
    k.bool(&mut m.whole);
    for v in m.reference.iter_mut().flatten() {
        k.f64(v);
    }
    k.u32(&mut m.completed);
    for p in &mut m.alarms.probes {
        for Relay { on, count } in p.alert.iter_mut().chain(p.danger.iter_mut()) {
            k.bool(on);
            k.u16(count);
        }
    }
}

impl<const C: usize, const R: usize> Monitor<C, R> {
    /// Size of the byte form, bytes.
    pub fn byte_len(&self) -> usize {
        let (mut m, mut all, mut one) = (self.clone(), Counter(16), Counter(0));
        fields(&mut all, &mut m, &mut 0, &mut false);
        let mut empty = Record::<f32, C>::EMPTY;
        record(&mut one, &mut empty);
        all.0 + R * one.0
    }

    /// Writes the byte form (module docs) into `out`, of
    /// [`Monitor::byte_len`] bytes.
    pub fn write_bytes(&self, out: &mut [u8]) -> Result<(), MonitorError> {
        if out.len() != self.byte_len() {
            return Err(MonitorError::State("the byte form's length"));
        }
        let mut w = Writer { out, at: 0 };
        w.put(&MAGIC);
        for v in [self.window, R, C] {
            w.put(&(v as u32).to_le_bytes());
        }
        let (mut m, mut kept, mut has_last) = (self.clone(), self.ring.len() as u32, self.last.is_some());
        fields(&mut w, &mut m, &mut kept, &mut has_last);
        let mut slots = self.ring.iter();
        for _ in 0..R {
            let mut r = slots.next().copied().unwrap_or(Record::<f32, C>::EMPTY);
            record(&mut w, &mut r);
        }
        Ok(())
    }

    /// Continues from a byte form of a monitor of the same capacities (of
    /// another window: the last revolutions it kept that this window holds);
    /// the error says what is refused (and the monitor stays as it was).
    pub fn read_bytes(&mut self, bytes: &[u8]) -> Result<(), MonitorError> {
        if bytes.len() != self.byte_len() {
            return Err(MonitorError::State("the byte form's length"));
        }
        let mut r = Reader { bytes, at: 0, bad: false };
        if r.take::<4>() != MAGIC {
            return Err(MonitorError::State("the byte form's header"));
        }
        let saved = u32::from_le_bytes(r.take()) as usize;
        for (v, what) in [(R, "ring's capacity"), (C, "probe capacity")] {
            if u32::from_le_bytes(r.take()) != v as u32 {
                return Err(MonitorError::State(what));
            }
        }
        let (mut m, mut kept, mut has_last) = (self.clone(), 0u32, false);
        fields(&mut r, &mut m, &mut kept, &mut has_last);
        if !has_last {
            m.last = None;
        }
        let kept = kept as usize;
        if kept > saved || saved > R {
            return Err(MonitorError::State("more revolutions kept than the window"));
        }
        // A monitor of another window keeps the last of them it has room for.
        m.ring.clear();
        for slot in 0..R {
            let mut rec = Record::<f32, C>::EMPTY;
            record(&mut r, &mut rec);
            if slot < kept && kept - slot <= m.window {
                m.ring.push_back(rec);
            }
        }
        if r.bad {
            return Err(MonitorError::State("a value that is not a number"));
        }
        *self = m;
        Ok(())
    }
}
