//! A rotor's model as bytes: its shaft ([`RotorModel`]), its [`Layout`],
//! its run's [`Parameters`] and the names of its elements. The std harness
//! writes it from a rotor file (which it reduces); the FMU reads it from its
//! `resources/` when it is instantiated, and the firmware's build from a
//! file, so that neither reduces a rotor nor needs the harness.
//!
//! ## Format (version 3)
//! Little-endian throughout; `f64` as IEEE-754 bits, counts and indices as
//! `u32` or `u8` as written below, strings as a `u8` length and UTF-8.
//!
//! | part | contents |
//! |---|---|
//! | header | `RBIM`, version `u32`, shaft pairs `h` `u32` |
//! | shaft | `M_h`, `K_h`, `G_h`, `C_e` (`h × h`, column-major), weight per g (`h`), Rayleigh ω (2), `I_p`, disc pairs (4 × `u32`) |
//! | layout | nonlinear pairs `u8`; bearings, coefficient rows, pedestals, rubs, rub tolerance, unbalance groups, probes (each list a `u8` count, then its items, fields in declaration order; a linear bearing's `interpolation` a `u8`, [`Interpolation::code`]) |
//! | parameters | count `u8`, then (name, `f64`) of every real parameter; count `u8`, then (name, `u8`) of every Boolean one |
//! | names | the rotor's name, then one per probe, rub, bearing, pedestal and unbalance group, in the layout's orders |
//! | directions | a `u8` a probe: bit 0 it reads x, bit 1 y |
//!
//! Decoding checks every count against the layout's capacities, every
//! index against the model's sizes ([`Layout::indices_fit`]) and every
//! value ([`Layout::validate`], [`Parameters::validate`]): bytes from a
//! file get an [`ImageError`], never a panic.

use core::fmt;

use heapless::Vec;

use crate::forces::looseness::Looseness;
use crate::forces::oil_film::ShortBearing;
use crate::forces::rub::Rub;
use crate::layout::{
    Bearing, BearingLaw, CasingCentre, Coefficients, ElementKind, Interpolation, Layout, LayoutError, Pedestal, Probe,
    RubSite, Unbalance,
};
use crate::params::{ParamError, Parameters, BOOLEAN_PARAMETERS, REAL_PARAMETERS};
use crate::RotorModel;

const MAGIC: [u8; 4] = *b"RBIM";
/// The format's version.
pub const VERSION: u32 = 3;

/// Why bytes are not a model image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImageError {
    /// Not an image, or of another version.
    Header,
    /// The image's shaft has this many pairs, the model `H` another.
    Size {
        /// The image's.
        image: usize,
        /// The model's.
        model: usize,
    },
    /// The bytes end inside this part.
    Truncated(&'static str),
    /// Bytes follow the image's end.
    Trailing,
    /// A list is longer than its capacity.
    Capacity(&'static str),
    /// A tag or index out of range, or a name not UTF-8, in this part.
    Invalid(&'static str),
    /// A parameter the model does not have.
    UnknownParameter,
    /// A parameter out of range.
    Parameter(ParamError),
    /// An element's value out of range.
    Element(LayoutError),
}

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ImageError::Header => write!(f, "not a rotorbed model image of version {VERSION}"),
            ImageError::Size { image, model } => {
                write!(f, "the image's shaft has {image} coordinate pairs, the simulator is compiled for {model}")
            }
            ImageError::Truncated(part) => write!(f, "the image ends inside its {part}"),
            ImageError::Trailing => write!(f, "bytes follow the image's end"),
            ImageError::Capacity(list) => write!(f, "the image holds more {list} than the simulator has room for"),
            ImageError::Invalid(part) => write!(f, "the image's {part} holds a tag, index or name out of range"),
            ImageError::UnknownParameter => write!(f, "the image names a parameter the simulator does not have"),
            ImageError::Parameter(e) => write!(f, "the image's parameter {e}"),
            ImageError::Element(e) => write!(f, "the image's {e}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ImageError {}

/// The names of an image's elements, borrowed from its bytes.
#[derive(Clone, Copy, Debug)]
pub struct Names<'a> {
    /// The rotor's.
    pub rotor: &'a str,
    bytes: &'a [u8],
    counts: [usize; 5],
}

/// What a name belongs to, in the image's order of names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Named {
    /// A probe.
    Probe,
    /// An element of a kind.
    Element(ElementKind),
}

const NAMED: [Named; 5] = [
    Named::Probe,
    Named::Element(ElementKind::Rub),
    Named::Element(ElementKind::Bearing),
    Named::Element(ElementKind::Pedestal),
    Named::Element(ElementKind::Unbalance),
];

impl<'a> Names<'a> {
    /// The name of the `index`th of `what`.
    pub fn of(&self, what: Named, index: usize) -> &'a str {
        let group = NAMED.iter().position(|&n| n == what).unwrap_or(0);
        let skip: usize = self.counts[..group].iter().sum::<usize>() + index;
        let mut r = Reader { bytes: self.bytes, at: 0, part: "names" };
        let mut name = "";
        for _ in 0..=skip {
            // (checked when the image was decoded)
            name = r.name().unwrap_or("");
        }
        name
    }
}

/// A decoded image: the layout, the parameters, the names; the shaft is
/// read into place by [`Image::shaft_into`] (it is large, and a
/// microcontroller keeps it in flash).
#[derive(Clone, Debug)]
pub struct Image<'a> {
    /// The shaft's coordinate pairs.
    pub pairs: usize,
    /// The layout.
    pub layout: Layout,
    /// The run's parameters.
    pub parameters: Parameters,
    /// The elements' names.
    pub names: Names<'a>,
    directions: &'a [u8],
    shaft: &'a [u8],
}

/// The one-plane matrices of the shaft part: `M_h`, `K_h`, `G_h`, `C_e`.
pub const SHAFT_MATRICES: usize = 4;

/// The bytes of the shaft part of an image of `h` pairs.
const fn shaft_bytes(h: usize) -> usize {
    8 * (SHAFT_MATRICES * h * h + h + 3) + 4 * 4
}

impl<'a> Image<'a> {
    /// Decodes `bytes`, checking everything (module docs).
    pub fn decode(bytes: &'a [u8]) -> Result<Self, ImageError> {
        let mut r = Reader { bytes, at: 0, part: "header" };
        if r.take(4)? != MAGIC || r.u32()? != VERSION {
            return Err(ImageError::Header);
        }
        let pairs = r.u32()? as usize;
        r.part = "shaft";
        if pairs == 0 || pairs > u8::MAX as usize {
            return Err(ImageError::Invalid("shaft"));
        }
        let shaft = r.take(shaft_bytes(pairs))?;
        let layout = read_layout(&mut r)?;
        layout.validate().map_err(ImageError::Element)?;
        if !layout.indices_fit(pairs) {
            return Err(ImageError::Invalid("layout"));
        }
        r.part = "parameters";
        let mut parameters = Parameters::default();
        for _ in 0..r.u8()? {
            let name = r.name()?;
            let value = r.f64()?;
            let p = REAL_PARAMETERS.iter().find(|p| p.name == name).ok_or(ImageError::UnknownParameter)?;
            (p.set)(&mut parameters, value);
        }
        for _ in 0..r.u8()? {
            let name = r.name()?;
            let value = r.u8()? != 0;
            let p = BOOLEAN_PARAMETERS.iter().find(|p| p.name == name).ok_or(ImageError::UnknownParameter)?;
            (p.set)(&mut parameters, value);
        }
        parameters.validate().map_err(ImageError::Parameter)?;
        r.part = "names";
        let rotor = r.name()?;
        let start = r.at;
        let counts = [
            layout.probes.len(),
            layout.rubs.len(),
            layout.bearings.len(),
            layout.pedestals.len(),
            layout.unbalances.len(),
        ];
        for _ in 0..counts.iter().sum::<usize>() {
            r.name()?;
        }
        let names = Names { rotor, bytes: &bytes[start..r.at], counts };
        r.part = "directions";
        let directions = r.take(layout.probes.len())?;
        if directions.iter().any(|&d| d == 0 || d > 3) {
            return Err(ImageError::Invalid("directions"));
        }
        if r.at != bytes.len() {
            return Err(ImageError::Trailing);
        }
        Ok(Self { pairs, layout, parameters, names, directions, shaft })
    }

    /// Which of x and y probe `i` reads.
    pub fn directions(&self, i: usize) -> [bool; 2] {
        let d = self.directions.get(i).copied().unwrap_or(3);
        [d & 1 != 0, d & 2 != 0]
    }

    /// Reads the shaft into `model` (`H` must be the image's pairs);
    /// checks that every number is finite and the planes' matrices
    /// symmetric where they must be.
    pub fn shaft_into<const H: usize>(&self, model: &mut RotorModel<H>) -> Result<(), ImageError> {
        if H != self.pairs {
            return Err(ImageError::Size { image: self.pairs, model: H });
        }
        let mut k = 0;
        let discs = self.shaft_numbers(&mut |v| {
            // The format's order: M_h, K_h, G_h, C_e (column-major, as
            // nalgebra stores them), the weight, the Rayleigh ω, I_p.
            let (hh, m) = (H * H, k / (H * H));
            match m {
                0 => model.mass.as_mut_slice()[k] = v,
                1 => model.stiffness.as_mut_slice()[k - hh] = v,
                2 => model.gyroscopic.as_mut_slice()[k - 2 * hh] = v,
                3 => model.element_damping.as_mut_slice()[k - 3 * hh] = v,
                _ => match k - 4 * hh {
                    i if i < H => model.weight_per_g[i] = v,
                    i if i < H + 2 => model.rayleigh_omega[i - H] = v,
                    _ => model.polar_inertia = v,
                },
            }
            k += 1;
        })?;
        model.disc1 = [discs[0], discs[1]];
        model.disc2 = [discs[2], discs[3]];
        Ok(())
    }

    /// Every number of the shaft, in the format's order (`M_h`, `K_h`,
    /// `G_h`, `C_e` column-major, the weight per g, the two Rayleigh ω, `I_p`),
    /// given to `out` after the checks of [`Image::shaft_into`]; the four
    /// disc indices. For a size known only at run time (a build script
    /// that writes the shaft as source).
    pub fn shaft_numbers(&self, out: &mut dyn FnMut(f64)) -> Result<[usize; 4], ImageError> {
        let h = self.pairs;
        let mut r = Reader { bytes: self.shaft, at: 0, part: "shaft" };
        for _ in 0..SHAFT_MATRICES * h * h + h + 3 {
            r.finite()?;
        }
        let mut discs = [0; 4];
        for d in discs.iter_mut() {
            let i = r.u32()? as usize;
            if !(i.is_multiple_of(2) && i < 2 * h + 2 * self.layout.pedestals.len()) {
                return Err(ImageError::Invalid("shaft"));
            }
            *d = i;
        }
        // Entry (i, j) of matrix m (0 M_h, 1 K_h, 3 C_e), column-major.
        let entry = |m: usize, i: usize, j: usize| {
            let at = 8 * (m * h * h + j * h + i);
            let mut b = [0; 8];
            b.copy_from_slice(&self.shaft[at..at + 8]);
            f64::from_le_bytes(b)
        };
        let symmetric = |m: usize| (0..h).all(|i| (0..i).all(|j| entry(m, i, j) == entry(m, j, i)));
        if !(symmetric(0) && symmetric(1) && symmetric(3)) {
            return Err(ImageError::Invalid("shaft"));
        }
        let mut r = Reader { bytes: self.shaft, at: 0, part: "shaft" };
        for _ in 0..SHAFT_MATRICES * h * h + h + 3 {
            out(r.f64()?);
        }
        Ok(discs)
    }
}

/// Writes little-endian pieces.
pub struct Writer<'o> {
    out: &'o mut dyn FnMut(&[u8]),
}

impl<'o> Writer<'o> {
    /// A writer into `out`.
    pub fn new(out: &'o mut dyn FnMut(&[u8])) -> Self {
        Self { out }
    }

    /// The header of an image of `pairs` shaft pairs.
    pub fn header(&mut self, pairs: usize) {
        (self.out)(&MAGIC);
        self.u32(VERSION);
        self.u32(pairs as u32);
    }

    /// A number.
    pub fn f64(&mut self, v: f64) {
        (self.out)(&v.to_le_bytes());
    }

    /// A count or index.
    pub fn u32(&mut self, v: u32) {
        (self.out)(&v.to_le_bytes());
    }

    fn u8(&mut self, v: u8) {
        (self.out)(&[v]);
    }

    /// A name (at most 255 bytes; longer ones are cut at a character).
    pub fn name(&mut self, s: &str) {
        let mut end = s.len().min(u8::MAX as usize);
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        self.u8(end as u8);
        (self.out)(&s.as_bytes()[..end]);
    }

    /// The directions part: which of x and y each probe reads.
    pub fn directions(&mut self, each: impl IntoIterator<Item = [bool; 2]>) {
        each.into_iter().for_each(|[x, y]| self.u8(x as u8 | (y as u8) << 1));
    }

    /// The shaft part of [`RotorModel`] `model`, `H` its pairs.
    pub fn shaft<const H: usize>(&mut self, model: &RotorModel<H>) {
        for m in [&model.mass, &model.stiffness, &model.gyroscopic, &model.element_damping] {
            m.iter().for_each(|&v| self.f64(v));
        }
        model.weight_per_g.iter().for_each(|&v| self.f64(v));
        model.rayleigh_omega.iter().for_each(|&v| self.f64(v));
        self.f64(model.polar_inertia);
        model.disc1.iter().chain(&model.disc2).for_each(|&i| self.u32(i as u32));
    }

    /// The shaft part from one plane's matrices given entry by entry
    /// (`entry(matrix, row, column)`, matrix 0 `M_h`, 1 `K_h`, 2 `G_h`,
    /// 3 `C_e`), for a size known only at run time.
    pub fn shaft_entries(
        &mut self,
        pairs: usize,
        entry: impl Fn(usize, usize, usize) -> f64,
        weight_per_g: impl Fn(usize) -> f64,
        rayleigh_omega: [f64; 2],
        polar_inertia: f64,
    ) {
        for m in 0..SHAFT_MATRICES {
            for j in 0..pairs {
                for i in 0..pairs {
                    self.f64(entry(m, i, j));
                }
            }
        }
        (0..pairs).for_each(|i| self.f64(weight_per_g(i)));
        rayleigh_omega.iter().for_each(|&v| self.f64(v));
        self.f64(polar_inertia);
        (0..4).for_each(|_| self.u32(0));
    }

    /// The layout part.
    pub fn layout(&mut self, l: &Layout) {
        self.u8(l.nonlinear_pairs);
        self.u8(l.bearings.len() as u8);
        for b in &l.bearings {
            self.u8(b.journal);
            self.u8(b.pedestal.unwrap_or(u8::MAX));
            match b.law {
                BearingLaw::Film(f) => {
                    self.u8(0);
                    [f.length, f.diameter, f.clearance, f.viscosity, f.wall_stiffness]
                        .into_iter()
                        .for_each(|v| self.f64(v));
                }
                BearingLaw::Linear { first, count, interpolation } => {
                    self.u8(1);
                    self.u8(first);
                    self.u8(count);
                    self.u8(interpolation.code());
                }
            }
        }
        self.u8(l.coefficients.len() as u8);
        for c in &l.coefficients {
            self.f64(c.speed);
            [c.stiffness, c.damping].iter().flatten().flatten().for_each(|&v| self.f64(v));
        }
        self.u8(l.pedestals.len() as u8);
        for p in &l.pedestals {
            let s = p.support;
            [p.mass, p.damping[0], p.damping[1], p.stiffness_x, s.foundation_stiffness, s.bolt_stiffness, s.gap]
                .into_iter()
                .for_each(|v| self.f64(v));
            self.u8(p.loose as u8);
        }
        self.u8(l.rubs.len() as u8);
        for r in &l.rubs {
            self.u8(r.pair);
            [r.rub.clearance, r.rub.stiffness, r.rub.friction, r.rub.disc_radius].into_iter().for_each(|v| self.f64(v));
            self.u8(r.enabled as u8);
            let (tag, a, b) = match r.centre {
                CasingCentre::Auto(w) => (0, w, 0.0),
                CasingCentre::Fixed([x, y]) => (1, x, y),
            };
            self.u8(tag);
            self.f64(a);
            self.f64(b);
        }
        self.f64(l.rub_tolerance);
        self.u8(l.unbalances.len() as u8);
        for u in &l.unbalances {
            [u.magnitude, u.phase[0], u.phase[1]].into_iter().for_each(|v| self.f64(v));
            self.u8(u.coordinates.len() as u8);
            u.coordinates.iter().for_each(|&c| self.u8(c));
        }
        self.u8(l.probes.len() as u8);
        for p in &l.probes {
            self.u8(p.coordinates.len() as u8);
            p.coordinates.iter().for_each(|&c| self.u8(c));
        }
    }

    /// The parameters part: every parameter of the tables.
    pub fn parameters(&mut self, p: &Parameters) {
        self.u8(REAL_PARAMETERS.len() as u8);
        for q in &REAL_PARAMETERS {
            self.name(q.name);
            self.f64((q.get)(p));
        }
        self.u8(BOOLEAN_PARAMETERS.len() as u8);
        for q in &BOOLEAN_PARAMETERS {
            self.name(q.name);
            self.u8((q.get)(p) as u8);
        }
    }
}

/// Reads little-endian pieces, naming the part it is in.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    part: &'static str,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], ImageError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or(ImageError::Truncated(self.part))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn u8(&mut self) -> Result<u8, ImageError> {
        Ok(self.take(1)?[0])
    }

    fn u32(&mut self) -> Result<u32, ImageError> {
        let mut b = [0; 4];
        b.copy_from_slice(self.take(4)?);
        Ok(u32::from_le_bytes(b))
    }

    fn f64(&mut self) -> Result<f64, ImageError> {
        let mut b = [0; 8];
        b.copy_from_slice(self.take(8)?);
        Ok(f64::from_le_bytes(b))
    }

    fn finite(&mut self) -> Result<f64, ImageError> {
        let v = self.f64()?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(ImageError::Invalid(self.part))
        }
    }

    fn flag(&mut self) -> Result<bool, ImageError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(ImageError::Invalid(self.part)),
        }
    }

    fn name(&mut self) -> Result<&'a str, ImageError> {
        let n = self.u8()? as usize;
        core::str::from_utf8(self.take(n)?).map_err(|_| ImageError::Invalid(self.part))
    }

    /// A list's count, within `capacity`.
    fn count(&mut self, capacity: usize, list: &'static str) -> Result<usize, ImageError> {
        let n = self.u8()? as usize;
        if n > capacity {
            return Err(ImageError::Capacity(list));
        }
        Ok(n)
    }

    fn matrix(&mut self) -> Result<[[f64; 2]; 2], ImageError> {
        Ok([[self.f64()?, self.f64()?], [self.f64()?, self.f64()?]])
    }
}

/// Pushes into a list whose capacity [`Reader::count`] checked.
fn push<T, const C: usize>(list: &mut Vec<T, C>, item: T) {
    let _ = list.push(item);
}

fn read_layout(r: &mut Reader) -> Result<Layout, ImageError> {
    r.part = "layout";
    let mut l = Layout::EMPTY;
    l.nonlinear_pairs = r.u8()?;
    for _ in 0..r.count(l.bearings.capacity(), "bearings")? {
        let journal = r.u8()?;
        let pedestal = match r.u8()? {
            u8::MAX => None,
            j => Some(j),
        };
        let law = match r.u8()? {
            0 => BearingLaw::Film(ShortBearing {
                length: r.f64()?,
                diameter: r.f64()?,
                clearance: r.f64()?,
                viscosity: r.f64()?,
                wall_stiffness: r.f64()?,
            }),
            1 => {
                let (first, count) = (r.u8()?, r.u8()?);
                let interpolation = Interpolation::from_code(r.u8()?).ok_or(ImageError::Invalid("layout"))?;
                BearingLaw::Linear { first, count, interpolation }
            }
            _ => return Err(ImageError::Invalid("layout")),
        };
        push(&mut l.bearings, Bearing { journal, pedestal, law });
    }
    for _ in 0..r.count(l.coefficients.capacity(), "rows of linear coefficients")? {
        let c = Coefficients { speed: r.f64()?, stiffness: r.matrix()?, damping: r.matrix()? };
        push(&mut l.coefficients, c);
    }
    for _ in 0..r.count(l.pedestals.capacity(), "pedestals")? {
        let (mass, dx, dy, stiffness_x) = (r.f64()?, r.f64()?, r.f64()?, r.f64()?);
        let support = Looseness { foundation_stiffness: r.f64()?, bolt_stiffness: r.f64()?, gap: r.f64()? };
        let loose = r.flag()?;
        push(&mut l.pedestals, Pedestal { mass, damping: [dx, dy], stiffness_x, support, loose });
    }
    for _ in 0..r.count(l.rubs.capacity(), "rubs")? {
        let pair = r.u8()?;
        let rub = Rub { clearance: r.f64()?, stiffness: r.f64()?, friction: r.f64()?, disc_radius: r.f64()? };
        let enabled = r.flag()?;
        let tag = r.u8()?;
        let (a, b) = (r.f64()?, r.f64()?);
        let centre = match tag {
            0 => CasingCentre::Auto(a),
            1 => CasingCentre::Fixed([a, b]),
            _ => return Err(ImageError::Invalid("layout")),
        };
        push(&mut l.rubs, RubSite { pair, rub, enabled, centre });
    }
    l.rub_tolerance = r.f64()?;
    for _ in 0..r.count(l.unbalances.capacity(), "unbalance groups")? {
        let (magnitude, c, s) = (r.f64()?, r.f64()?, r.f64()?);
        let mut coordinates = Vec::new();
        for _ in 0..r.count(coordinates.capacity(), "nodes of an unbalance group")? {
            push(&mut coordinates, r.u8()?);
        }
        push(&mut l.unbalances, Unbalance { magnitude, phase: [c, s], coordinates });
    }
    for _ in 0..r.count(l.probes.capacity(), "probes")? {
        let mut coordinates = Vec::new();
        for _ in 0..r.count(coordinates.capacity(), "nodes of a probe")? {
            push(&mut coordinates, r.u8()?);
        }
        push(&mut l.probes, Probe { coordinates });
    }
    Ok(l)
}
