//! Exact multivariate polynomials and rational functions over atoms: the
//! arithmetic under the normal form of [`super::normal`].
//!
//! An atom is whatever the algebra treats as an independent variable: a
//! symbol, `pi`, the square root of a square-free integer, or `sin`, `cos`,
//! `exp`, `abs`, `sqrt` of a canonical argument. Four relations are applied
//! after every product, so that a value has one reduced representative:
//! `sqrt(n)^2 = n` (arithmetic in Q(sqrt 2, sqrt 3, ...) is canonical),
//! `sin(u)^2 = 1 - cos(u)^2` (canonical modulo the Pythagorean identity),
//! `sqrt(u)^2 = u` and `abs(u)^2 = u^2` for a polynomial `u`. The relations
//! have pairwise coprime leading monomials, so the reduced form of zero is the zero polynomial and
//! the zero test is exact.
//!
//! Greatest common divisors are computed in the free polynomial ring, atoms
//! taken as independent variables: a common divisor found there divides in
//! the reduced ring too, so every cancellation is a true one.

use crate::expr::Expr;
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};
use std::rc::Rc;

/// An independent variable of the polynomial ring (cheap to clone).
pub type Atom = Rc<AtomKind>;

/// What an atom stands for. The variant order is the order factors print in
/// (`2*sqrt(2)*pi*r*sin(phi)`), and the lexicographic variable order.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AtomKind {
    /// `sqrt(n)` of a square-free integer `n > 1`, normally a prime.
    Surd(BigInt),
    /// `pi` outside a trigonometric argument.
    Pi,
    /// A named symbol.
    Sym(String),
    /// `sin(u)` of a canonical argument (never a multiple of another atom's).
    Sin(Expr),
    /// `cos(u)` of a canonical argument.
    Cos(Expr),
    /// `exp(u)` of a canonical argument, opaque.
    Exp(Expr),
    /// `atan2(y, x)` of canonical arguments (`atan(v)` is `atan2(v, 1)`),
    /// never at an exact angle; its sine and cosine are algebraic in `x`, `y`.
    Atan2 { y: Expr, x: Expr },
    /// `asin(v)` of a canonical argument, never at an exact angle.
    Asin(Expr),
    /// `acos(v)` of a canonical argument, never at an exact angle.
    Acos(Expr),
    /// `abs(u)` of a non-constant canonical argument; `square` is `u^2` when
    /// `u` is a polynomial, which gives the relation `abs(u)^2 = u^2` (so the
    /// sign `u/abs(u)` squares to 1).
    Abs { arg: Expr, square: Option<Poly> },
    /// `sqrt(u)` of a non-constant canonical argument; `square` is `u` when
    /// `u` is a polynomial, which gives the relation `sqrt(u)^2 = u`.
    Root { arg: Expr, square: Option<Poly> },
    /// A sub-expression the normal form keeps as it is (a division by an
    /// exact zero, or a power too large to expand).
    Opaque(Expr),
}

impl AtomKind {
    /// Whether the atom is a number (it does not count towards the degree
    /// that orders printed terms).
    fn is_number(&self) -> bool {
        matches!(self, AtomKind::Surd(_) | AtomKind::Pi)
    }

    /// Whether a relation reduces the square of the atom.
    fn has_relation(&self) -> bool {
        matches!(
            self,
            AtomKind::Surd(_)
                | AtomKind::Sin(_)
                | AtomKind::Root {
                    square: Some(_),
                    ..
                }
                | AtomKind::Abs {
                    square: Some(_),
                    ..
                }
        )
    }

    /// What the square of the atom reduces to, if a relation applies.
    fn square(&self) -> Option<Poly> {
        match self {
            AtomKind::Surd(n) => Some(Poly::constant(BigRational::from_integer(n.clone()))),
            AtomKind::Sin(u) => {
                let cos = Poly::atom(Rc::new(AtomKind::Cos(u.clone())));
                Some(Poly::one().sub(&cos.mul_raw(&cos)))
            }
            AtomKind::Root { square, .. } | AtomKind::Abs { square, .. } => square.clone(),
            _ => None,
        }
    }
}

/// A monomial: atoms with positive exponents, sorted by atom.
pub type Mono = Vec<(Atom, u32)>;

/// A polynomial with exact rational coefficients; no zero coefficient is stored.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Poly {
    terms: BTreeMap<Mono, BigRational>,
}

fn mono_mul(a: &[(Atom, u32)], b: &[(Atom, u32)]) -> Mono {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            Ordering::Less => {
                out.push(a[i].clone());
                i += 1;
            }
            Ordering::Greater => {
                out.push(b[j].clone());
                j += 1;
            }
            Ordering::Equal => {
                out.push((a[i].0.clone(), a[i].1.saturating_add(b[j].1)));
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

/// `a / b` if `b` divides `a`.
fn mono_div(a: &[(Atom, u32)], b: &[(Atom, u32)]) -> Option<Mono> {
    let mut out = Vec::with_capacity(a.len());
    let mut j = 0;
    for (atom, e) in a {
        if j < b.len() && b[j].0 == *atom {
            match e.cmp(&b[j].1) {
                Ordering::Less => return None,
                Ordering::Equal => {}
                Ordering::Greater => out.push((atom.clone(), e - b[j].1)),
            }
            j += 1;
        } else if j < b.len() && b[j].0 < *atom {
            return None;
        } else {
            out.push((atom.clone(), *e));
        }
    }
    (j == b.len()).then_some(out)
}

/// The lexicographic monomial order, smaller atoms more significant: the
/// order polynomial division uses.
fn lex_cmp(a: &[(Atom, u32)], b: &[(Atom, u32)]) -> Ordering {
    let (mut i, mut j) = (0, 0);
    loop {
        match (a.get(i), b.get(j)) {
            (None, None) => return Ordering::Equal,
            (Some(_), None) => return Ordering::Greater,
            (None, Some(_)) => return Ordering::Less,
            (Some((x, ex)), Some((y, ey))) => match x.cmp(y) {
                Ordering::Less => return Ordering::Greater,
                Ordering::Greater => return Ordering::Less,
                Ordering::Equal if ex != ey => return ex.cmp(ey),
                Ordering::Equal => {
                    i += 1;
                    j += 1;
                }
            },
        }
    }
}

/// The degree in the non-numeric atoms.
fn symbolic_degree(m: &[(Atom, u32)]) -> u32 {
    m.iter()
        .filter(|(a, _)| !a.is_number())
        .map(|(_, e)| e)
        .sum()
}

/// The order terms print in: symbolic degree descending, then total degree
/// descending, then lexicographically by atom.
fn display_cmp(a: &[(Atom, u32)], b: &[(Atom, u32)]) -> Ordering {
    symbolic_degree(b)
        .cmp(&symbolic_degree(a))
        .then_with(|| {
            let total = |m: &[(Atom, u32)]| m.iter().map(|(_, e)| e).sum::<u32>();
            total(b).cmp(&total(a))
        })
        .then_with(|| lex_cmp(b, a))
}

/// The positive rational `g` such that `values / g` are coprime integers.
pub fn rational_content<'a>(values: impl Iterator<Item = &'a BigRational>) -> BigRational {
    let mut num = BigInt::zero();
    let mut den = BigInt::one();
    for v in values {
        num = num.gcd(v.numer());
        den = den.lcm(v.denom());
    }
    if num.is_zero() {
        BigRational::one()
    } else {
        BigRational::new(num, den)
    }
}

impl Poly {
    pub fn zero() -> Poly {
        Poly::default()
    }

    pub fn one() -> Poly {
        Poly::constant(BigRational::one())
    }

    pub fn constant(c: BigRational) -> Poly {
        let mut p = Poly::zero();
        p.add_term(Vec::new(), c);
        p
    }

    pub fn atom(a: Atom) -> Poly {
        Poly::monomial(vec![(a, 1)], BigRational::one())
    }

    /// The single term `c * m` (`m` sorted by atom, exponents positive).
    pub fn monomial(m: Mono, c: BigRational) -> Poly {
        let mut p = Poly::zero();
        p.add_term(m, c);
        p
    }

    /// The largest exponent of any atom.
    pub fn max_exponent(&self) -> u32 {
        self.terms
            .keys()
            .flat_map(|m| m.iter().map(|(_, e)| *e))
            .max()
            .unwrap_or(0)
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value, if the polynomial is a number.
    pub fn as_constant(&self) -> Option<BigRational> {
        match self.terms.len() {
            0 => Some(BigRational::zero()),
            1 => self.terms.get(&Vec::new()).cloned(),
            _ => None,
        }
    }

    /// Whether the polynomial is a number: its atoms are surds and `pi` only.
    fn is_number(&self) -> bool {
        self.atoms().iter().all(|a| a.is_number())
    }

    /// The terms in print order: degree in the non-numeric atoms descending,
    /// then total degree descending, then lexicographically by atom.
    pub fn display_terms(&self) -> Vec<(&Mono, &BigRational)> {
        let mut terms: Vec<_> = self.terms.iter().collect();
        terms.sort_by(|a, b| display_cmp(a.0, b.0));
        terms
    }

    /// The coefficient of the first printed term (the one whose sign is
    /// normalised), zero for the zero polynomial.
    pub fn leading_coefficient(&self) -> BigRational {
        self.terms
            .iter()
            .min_by(|a, b| display_cmp(a.0, b.0))
            .map(|(_, c)| c.clone())
            .unwrap_or_else(BigRational::zero)
    }

    fn add_term(&mut self, m: Mono, c: BigRational) {
        if c.is_zero() {
            return;
        }
        match self.terms.entry(m) {
            std::collections::btree_map::Entry::Vacant(v) => {
                v.insert(c);
            }
            std::collections::btree_map::Entry::Occupied(mut o) => {
                *o.get_mut() += c;
                if o.get().is_zero() {
                    o.remove();
                }
            }
        }
    }

    pub fn add(&self, other: &Poly) -> Poly {
        let mut out = self.clone();
        for (m, c) in &other.terms {
            out.add_term(m.clone(), c.clone());
        }
        out
    }

    pub fn sub(&self, other: &Poly) -> Poly {
        let mut out = self.clone();
        for (m, c) in &other.terms {
            out.add_term(m.clone(), -c.clone());
        }
        out
    }

    pub fn neg(&self) -> Poly {
        self.scale(&-BigRational::one())
    }

    pub fn scale(&self, k: &BigRational) -> Poly {
        if k.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: self.terms.iter().map(|(m, c)| (m.clone(), c * k)).collect(),
        }
    }

    /// The product in the free ring (no relation applied).
    fn mul_raw(&self, other: &Poly) -> Poly {
        let mut out = Poly::zero();
        for (ma, ca) in &self.terms {
            for (mb, cb) in &other.terms {
                out.add_term(mono_mul(ma, mb), ca * cb);
            }
        }
        out
    }

    fn mul_mono_raw(&self, m: &[(Atom, u32)], c: &BigRational) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(mm, cc)| (mono_mul(mm, m), cc * c))
                .collect(),
        }
    }

    fn pow_raw(&self, n: u32) -> Poly {
        let mut out = Poly::one();
        for _ in 0..n {
            out = out.mul_raw(self);
        }
        out
    }

    /// The product, reduced by the atom relations.
    pub fn mul(&self, other: &Poly) -> Poly {
        self.mul_raw(other).reduced()
    }

    /// The product, reduced, and whether a relation rewrote it (then factors
    /// coprime to both operands may have appeared).
    fn mul_tracked(&self, other: &Poly) -> (Poly, bool) {
        let raw = self.mul_raw(other);
        let rewritten = raw.is_reducible();
        (raw.reduced(), rewritten)
    }

    /// The `n`-th power by repeated squaring, reduced.
    pub fn pow(&self, n: u32) -> Poly {
        let mut out = Poly::one();
        let mut base = self.clone();
        let mut n = n;
        while n > 0 {
            if n & 1 == 1 {
                out = out.mul(&base);
            }
            n >>= 1;
            if n > 0 {
                base = base.mul(&base);
            }
        }
        out
    }

    /// Applies the relations `sqrt(n)^2 = n`, `sin(u)^2 = 1 - cos(u)^2`,
    /// `sqrt(u)^2 = u`, `abs(u)^2 = u^2` until no monomial has a reducible
    /// square.
    fn reduced(self) -> Poly {
        if !self.is_reducible() {
            return self;
        }
        let mut out = Poly::zero();
        for (m, c) in self.terms {
            reduce_term(m, c, &mut out);
        }
        out
    }

    /// Whether a monomial has a square a relation reduces.
    fn is_reducible(&self) -> bool {
        self.terms
            .keys()
            .any(|m| m.iter().any(|(a, e)| *e >= 2 && a.has_relation()))
    }

    /// The atoms any term mentions.
    pub fn atoms(&self) -> BTreeSet<Atom> {
        self.terms
            .keys()
            .flat_map(|m| m.iter().map(|(a, _)| a.clone()))
            .collect()
    }

    /// The positive rational content: `self / content` has coprime integer coefficients.
    pub fn numeric_content(&self) -> BigRational {
        rational_content(self.terms.values())
    }

    /// The monomial dividing every term with the largest exponents.
    fn monomial_content(&self) -> Mono {
        let mut iter = self.terms.keys();
        let Some(first) = iter.next() else {
            return Vec::new();
        };
        let mut g = first.clone();
        for m in iter {
            g.retain_mut(|(a, e)| match m.iter().find(|(b, _)| b == a) {
                Some((_, f)) => {
                    *e = (*e).min(*f);
                    true
                }
                None => false,
            });
            if g.is_empty() {
                break;
            }
        }
        g
    }

    fn divide_monomial(&self, m: &[(Atom, u32)]) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .filter_map(|(mm, c)| Some((mono_div(mm, m)?, c.clone())))
                .collect(),
        }
    }

    fn degree_in(&self, x: &Atom) -> u32 {
        self.terms
            .keys()
            .filter_map(|m| m.iter().find(|(a, _)| a == x).map(|(_, e)| *e))
            .max()
            .unwrap_or(0)
    }

    /// The coefficients of the powers of `x` (each free of `x`).
    fn coefficients_in(&self, x: &Atom) -> BTreeMap<u32, Poly> {
        let mut out: BTreeMap<u32, Poly> = BTreeMap::new();
        for (m, c) in &self.terms {
            let mut rest = m.clone();
            let e = match rest.iter().position(|(a, _)| a == x) {
                Some(i) => rest.remove(i).1,
                None => 0,
            };
            out.entry(e).or_default().add_term(rest, c.clone());
        }
        out
    }

    /// `self / d` in the free ring, if `d` divides `self` exactly.
    pub fn div_exact(&self, d: &Poly) -> Option<Poly> {
        let (lead_m, lead_c) = d.terms.iter().max_by(|a, b| lex_cmp(a.0, b.0))?;
        let mut rem = self.clone();
        let mut quot = Poly::zero();
        while let Some((m, c)) = rem.terms.iter().max_by(|a, b| lex_cmp(a.0, b.0)) {
            let qm = mono_div(m, lead_m)?;
            let qc = c / lead_c;
            for (dm, dc) in &d.terms {
                rem.add_term(mono_mul(dm, &qm), -(dc * &qc));
            }
            quot.add_term(qm, qc);
        }
        Some(quot)
    }

    /// The greatest common divisor in the free ring, with coprime integer
    /// coefficients and its first printed coefficient positive; `gcd(0, 0) = 1`.
    pub fn gcd(&self, other: &Poly) -> Poly {
        gcd(self, other).map_or_else(Poly::one, |g| g.normalized())
    }

    /// `self` divided by its numeric content, first printed coefficient positive.
    fn normalized(&self) -> Poly {
        if self.is_zero() {
            return Poly::one();
        }
        let mut k = self.numeric_content().recip();
        if self.leading_coefficient().is_negative() {
            k = -k;
        }
        self.scale(&k)
    }
}

fn reduce_term(m: Mono, c: BigRational, out: &mut Poly) {
    let found = m
        .iter()
        .enumerate()
        .find_map(|(i, (a, e))| (*e >= 2).then(|| a.square().map(|sq| (i, *e, sq)))?);
    let Some((i, e, square)) = found else {
        out.add_term(m, c);
        return;
    };
    let mut rest = m;
    if e % 2 == 1 {
        rest[i].1 = 1;
    } else {
        rest.remove(i);
    }
    for (fm, fc) in square.pow_raw(e / 2).terms {
        reduce_term(mono_mul(&rest, &fm), &c * fc, out);
    }
}

/// The gcd in the free ring, up to a rational factor; `None` when it is not
/// found within the size bounds (then the caller cancels nothing, which
/// leaves a fraction exact but not in lowest terms).
///
/// The cheap answers come first: a constant, a coprimality proof by modular
/// images ([`coprime_by_images`], the usual case in the derivations), one
/// polynomial dividing the other. Only then the recursive primitive remainder
/// sequence, whose intermediate results are bounded by [`MAX_GCD_TERMS`] and
/// [`MAX_GCD_BITS`].
fn gcd(a: &Poly, b: &Poly) -> Option<Poly> {
    if a.is_zero() {
        return Some(b.clone());
    }
    if b.is_zero() {
        return Some(a.clone());
    }
    if a.as_constant().is_some() || b.as_constant().is_some() || coprime_by_images(a, b) {
        return Some(Poly::one());
    }
    let (small, large) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    if large.div_exact(small).is_some() {
        return Some(small.clone());
    }
    let (va, vb) = (a.atoms(), b.atoms());
    if let Some(x) = va.iter().find(|x| !vb.contains(*x)) {
        return gcd(&content_in(a, x)?, b);
    }
    if let Some(x) = vb.iter().find(|x| !va.contains(*x)) {
        return gcd(a, &content_in(b, x)?);
    }
    let x = va.iter().next()?;
    let (ca, cb) = (content_in(a, x)?, content_in(b, x)?);
    let c = gcd(&ca, &cb)?;
    let g = primitive_prs(a.div_exact(&ca)?, b.div_exact(&cb)?, x)?;
    Some(c.mul_raw(&g))
}

/// Above this many terms an intermediate result of the remainder sequence
/// ends the gcd search (the fraction is then left uncancelled, still exact).
const MAX_GCD_TERMS: usize = 400;
/// Above this many bits in a coefficient's numerator or denominator an
/// intermediate result ends the gcd search likewise.
const MAX_GCD_BITS: u64 = 2048;

/// Whether an intermediate polynomial of the gcd search is too large.
fn too_large_for_gcd(p: &Poly) -> bool {
    p.len() > MAX_GCD_TERMS
        || p.terms
            .values()
            .any(|c| c.numer().bits() > MAX_GCD_BITS || c.denom().bits() > MAX_GCD_BITS)
}

/// The prime of the modular images, `2^61 - 1`.
const PRIME: u64 = (1 << 61) - 1;

fn mul_mod(a: u64, b: u64) -> u64 {
    // The remainder is below PRIME < 2^64, so the narrowing is exact.
    (u128::from(a) * u128::from(b) % u128::from(PRIME)) as u64
}

fn pow_mod(mut a: u64, mut n: u64) -> u64 {
    let mut out = 1;
    while n > 0 {
        if n & 1 == 1 {
            out = mul_mod(out, a);
        }
        a = mul_mod(a, a);
        n >>= 1;
    }
    out
}

/// The inverse of a non-zero residue (Fermat).
fn inv_mod(a: u64) -> u64 {
    pow_mod(a, PRIME - 2)
}

fn sub_mod(a: u64, b: u64) -> u64 {
    if a >= b {
        a - b
    } else {
        a + PRIME - b
    }
}

/// `c mod PRIME`, `None` when the denominator is divisible by it.
fn residue(c: &BigRational) -> Option<u64> {
    let p = BigInt::from(PRIME);
    let reduce = |n: &BigInt| -> u64 {
        let r = n.mod_floor(&p);
        r.iter_u64_digits().next().unwrap_or(0)
    };
    let d = reduce(c.denom());
    (d != 0).then(|| mul_mod(reduce(c.numer()), inv_mod(d)))
}

/// The image of `p` in `Z_PRIME[x]`, every other atom replaced by its value
/// in `values`: coefficients from the constant term up.
fn univariate_image(p: &Poly, x: &Atom, values: &BTreeMap<Atom, u64>) -> Option<Vec<u64>> {
    let mut out = vec![0; p.degree_in(x) as usize + 1];
    for (m, c) in &p.terms {
        let mut v = residue(c)?;
        let mut e = 0;
        for (a, k) in m {
            if a == x {
                e = *k as usize;
            } else {
                v = mul_mod(v, pow_mod(*values.get(a)?, u64::from(*k)));
            }
        }
        out[e] = (out[e] + v) % PRIME;
    }
    Some(out)
}

/// The degree of the gcd of two univariate polynomials over `Z_PRIME`
/// (Euclid's algorithm; both non-zero).
fn univariate_gcd_degree(mut a: Vec<u64>, mut b: Vec<u64>) -> usize {
    let trim = |v: &mut Vec<u64>| {
        while v.last() == Some(&0) {
            v.pop();
        }
    };
    trim(&mut a);
    trim(&mut b);
    while !b.is_empty() {
        while a.len() >= b.len() {
            let lead = b.last().copied().unwrap_or(1);
            let f = mul_mod(a.last().copied().unwrap_or(0), inv_mod(lead));
            let shift = a.len() - b.len();
            for (i, &bi) in b.iter().enumerate() {
                a[shift + i] = sub_mod(a[shift + i], mul_mod(f, bi));
            }
            trim(&mut a);
            if a.is_empty() {
                break;
            }
        }
        std::mem::swap(&mut a, &mut b);
    }
    a.len().saturating_sub(1)
}

/// Whether `a` and `b` are certainly coprime in the free ring: for every atom
/// `x` they share, the images with the other atoms replaced by fixed
/// pseudo-random residues have a gcd of degree 0 in `x`, and the leading
/// coefficient of `a` in `x` does not vanish there. A common factor `g`
/// (primitive over the integers, Gauss) maps to a common factor of the images
/// whose degree in `x` is that of `g` (its leading coefficient divides `a`'s),
/// so `g` has degree 0 in every atom. `false` means "not proven", never
/// "not coprime".
fn coprime_by_images(a: &Poly, b: &Poly) -> bool {
    let shared: Vec<Atom> = a.atoms().intersection(&b.atoms()).cloned().collect();
    if shared.is_empty() {
        return false;
    }
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let values: BTreeMap<Atom, u64> = a
        .atoms()
        .union(&b.atoms())
        .map(|atom| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (atom.clone(), 2 + state % (PRIME - 2))
        })
        .collect();
    shared.iter().all(|x| {
        let (Some(ia), Some(ib)) = (
            univariate_image(a, x, &values),
            univariate_image(b, x, &values),
        ) else {
            return false;
        };
        ia.last().is_some_and(|&lead| lead != 0) && univariate_gcd_degree(ia, ib) == 0
    })
}

/// The largest monomial dividing both `a` and `b`.
fn common_monomial(a: &Poly, b: &Poly) -> Mono {
    let b_content = b.monomial_content();
    a.monomial_content()
        .into_iter()
        .filter_map(|(x, e)| {
            let f = b_content.iter().find(|(y, _)| *y == x)?.1;
            Some((x, e.min(f)))
        })
        .collect()
}

/// The gcd of the coefficients of `p` as a polynomial in `x`.
fn content_in(p: &Poly, x: &Atom) -> Option<Poly> {
    let mut coeffs = p.coefficients_in(x).into_values();
    let mut g = coeffs.next()?;
    for c in coeffs {
        if g.as_constant().is_some() {
            break;
        }
        g = gcd(&g, &c)?;
    }
    Some(g.normalized())
}

/// The gcd of two polynomials primitive in `x` that both mention `x`, by the
/// primitive polynomial remainder sequence.
fn primitive_prs(a: Poly, b: Poly, x: &Atom) -> Option<Poly> {
    let (mut a, mut b) = if a.degree_in(x) >= b.degree_in(x) {
        (a, b)
    } else {
        (b, a)
    };
    loop {
        let r = pseudo_remainder(&a, &b, x)?;
        if r.is_zero() {
            return Some(b.normalized());
        }
        if r.degree_in(x) == 0 {
            return Some(Poly::one());
        }
        if too_large_for_gcd(&r) {
            return None;
        }
        let pr = r.div_exact(&content_in(&r, x)?)?;
        a = b;
        b = pr;
    }
}

/// The remainder of `a` by `b` in `x`, each step multiplied through by the
/// leading coefficient of `b` so that no division is needed.
fn pseudo_remainder(a: &Poly, b: &Poly, x: &Atom) -> Option<Poly> {
    let coeffs_b = b.coefficients_in(x);
    let (&n, lc_b) = coeffs_b.last_key_value()?;
    let mut r = a.clone();
    while !r.is_zero() {
        let coeffs_r = r.coefficients_in(x);
        let (&d, lc_r) = coeffs_r.last_key_value()?;
        if d < n {
            break;
        }
        let shift: Mono = if d > n {
            vec![(x.clone(), d - n)]
        } else {
            Vec::new()
        };
        let t = lc_r.mul_mono_raw(&shift, &BigRational::one()).mul_raw(b);
        r = lc_b.mul_raw(&r).sub(&t);
        let k = r.numeric_content().recip();
        r = r.scale(&k);
        if too_large_for_gcd(&r) {
            return None;
        }
    }
    Some(r)
}

/// A quotient of polynomials in lowest terms: `num / den` with a numeric
/// `den` free of surds (a symbolic one may keep them: rationalising it would
/// add zeros), coprime integer coefficients in `den` and its first printed
/// term positive (`den = 1` for a polynomial).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct RatFunc {
    num: Poly,
    den: Poly,
}

impl RatFunc {
    pub fn from_poly(p: Poly) -> RatFunc {
        RatFunc {
            num: p,
            den: Poly::one(),
        }
    }

    pub fn zero() -> RatFunc {
        RatFunc::from_poly(Poly::zero())
    }

    pub fn one() -> RatFunc {
        RatFunc::from_poly(Poly::one())
    }

    pub fn constant(c: BigRational) -> RatFunc {
        RatFunc::from_poly(Poly::constant(c))
    }

    pub fn atom(a: Atom) -> RatFunc {
        RatFunc::from_poly(Poly::atom(a))
    }

    /// `num / den` in lowest terms; `None` when `den` is zero.
    pub fn new(num: Poly, den: Poly) -> Option<RatFunc> {
        (!den.is_zero()).then(|| RatFunc::normalize(num, den))
    }

    pub fn numer(&self) -> &Poly {
        &self.num
    }

    pub fn denom(&self) -> &Poly {
        &self.den
    }

    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// The value, if it is a number.
    pub fn as_constant(&self) -> Option<BigRational> {
        self.den.as_constant().and(self.num.as_constant())
    }

    /// The number of terms of numerator and denominator: how complicated it is.
    pub fn size(&self) -> usize {
        self.num.len() + self.den.len()
    }

    fn normalize(num: Poly, den: Poly) -> RatFunc {
        if num.is_zero() {
            return RatFunc::zero();
        }
        let (mut num, mut den) = (num, den);
        // Rationalise a numeric denominator: den = a + b*sqrt(n) times its
        // conjugate a - b*sqrt(n) is free of sqrt(n) (den has degree <= 1 in
        // it after reduction). Only for numbers a, b: a symbolic conjugate
        // vanishes where den does not (`2 sin(x) - sqrt(3)` at `x = pi/3`),
        // and the product would be 0/0 there.
        while let Some(s) = den
            .atoms()
            .into_iter()
            .find(|a| matches!(**a, AtomKind::Surd(_)))
        {
            let parts = den.coefficients_in(&s);
            let (a, b) = (
                parts.get(&0).cloned().unwrap_or_default(),
                parts.get(&1).cloned().unwrap_or_default(),
            );
            if !(a.is_number() && b.is_number()) {
                break;
            }
            let conj = a.sub(&b.mul_raw(&Poly::atom(s)));
            num = num.mul(&conj);
            den = den.mul(&conj);
        }
        let common = common_monomial(&num, &den);
        if !common.is_empty() {
            num = num.divide_monomial(&common);
            den = den.divide_monomial(&common);
        }
        // A monomial's divisors are monomials, already cancelled above.
        if num.len() > 1 && den.len() > 1 {
            let g = den.gcd(&num);
            if g.as_constant().is_none() {
                if let (Some(n), Some(d)) = (num.div_exact(&g), den.div_exact(&g)) {
                    num = n;
                    den = d;
                }
            }
        }
        RatFunc::coprime(num, den)
    }

    /// `num / den` for coprime `num` and `den` (surd-free if numeric): only the numeric
    /// content and the sign of `den` are normalised.
    fn coprime(num: Poly, den: Poly) -> RatFunc {
        if num.is_zero() {
            return RatFunc::zero();
        }
        if let Some(c) = den.as_constant() {
            return RatFunc::from_poly(num.scale(&c.recip()));
        }
        let mut k = den.numeric_content().recip();
        if den.leading_coefficient().is_negative() {
            k = -k;
        }
        RatFunc {
            num: num.scale(&k),
            den: den.scale(&k),
        }
    }

    /// `a / g` and `b / g` with `g = gcd(a, b)`: their common monomial
    /// factor first, then the gcd of what is left (monomials have only
    /// monomial divisors). `None` when nothing cancels or the gcd is not
    /// found.
    fn cancel(a: &Poly, b: &Poly) -> Option<(Poly, Poly)> {
        let common = common_monomial(a, b);
        let (a, b) = if common.is_empty() {
            (a.clone(), b.clone())
        } else {
            (a.divide_monomial(&common), b.divide_monomial(&common))
        };
        if a.len() > 1 && b.len() > 1 {
            if let Some(g) = gcd(&a, &b).filter(|g| g.as_constant().is_none()) {
                if let (Some(a), Some(b)) = (a.div_exact(&g), b.div_exact(&g)) {
                    return Some((a, b));
                }
            }
        }
        (!common.is_empty()).then_some((a, b))
    }

    /// The sum. With `g = gcd(b, d)` (Henrici): `a/b + c/d = (a*(d/g) +
    /// c*(b/g)) / (b*d/g)`, and the only common factor left divides `g`;
    /// when a relation rewrote a product the general normalisation runs.
    pub fn add(&self, other: &RatFunc) -> RatFunc {
        if self.den == other.den {
            let num = self.num.add(&other.num);
            if self.den.as_constant().is_some() {
                return RatFunc::from_poly(num);
            }
            return RatFunc::normalize(num, self.den.clone());
        }
        if self.den.as_constant().is_some() || other.den.as_constant().is_some() {
            let (a, b, c, d) = if self.den.as_constant().is_some() {
                (&other.num, &other.den, &self.num, &self.den)
            } else {
                (&self.num, &self.den, &other.num, &other.den)
            };
            // a/b + c/k with a number k: (a*k + c*b) / (b*k); b is coprime
            // to a, hence to the numerator, unless a relation applied.
            let k = d.as_constant().unwrap_or_else(BigRational::one);
            let (cb, rewritten) = c.mul_tracked(b);
            let num = a.scale(&k).add(&cb);
            let den = b.scale(&k);
            return if rewritten {
                RatFunc::normalize(num, den)
            } else {
                RatFunc::coprime(num, den)
            };
        }
        let (b1, d1) =
            RatFunc::cancel(&self.den, &other.den).unwrap_or((self.den.clone(), other.den.clone()));
        let (ad, r1) = self.num.mul_tracked(&d1);
        let (cb, r2) = other.num.mul_tracked(&b1);
        let num = ad.add(&cb);
        let (den, r3) = self.den.mul_tracked(&d1);
        if r1 || r2 || r3 || d1 != other.den {
            return RatFunc::normalize(num, den);
        }
        RatFunc::coprime(num, den)
    }

    pub fn neg(&self) -> RatFunc {
        RatFunc {
            num: self.num.neg(),
            den: self.den.clone(),
        }
    }

    pub fn sub(&self, other: &RatFunc) -> RatFunc {
        self.add(&other.neg())
    }

    /// The product, cross-cancelled: `(a/b) (c/d) = (a/g1)(c/g2) /
    /// ((b/g2)(d/g1))` with `g1 = gcd(a, d)`, `g2 = gcd(c, b)`, which is in
    /// lowest terms unless a relation rewrote the numerators' product (then
    /// the general normalisation runs).
    pub fn mul(&self, other: &RatFunc) -> RatFunc {
        if self.den.as_constant().is_some() && other.den.as_constant().is_some() {
            return RatFunc::from_poly(self.num.mul(&other.num));
        }
        if self.is_zero() || other.is_zero() {
            return RatFunc::zero();
        }
        let (a, d) =
            RatFunc::cancel(&self.num, &other.den).unwrap_or((self.num.clone(), other.den.clone()));
        let (c, b) =
            RatFunc::cancel(&other.num, &self.den).unwrap_or((other.num.clone(), self.den.clone()));
        let (num, num_rewritten) = a.mul_tracked(&c);
        let (den, den_rewritten) = b.mul_tracked(&d);
        if num_rewritten || den_rewritten {
            RatFunc::normalize(num, den)
        } else {
            RatFunc::coprime(num, den)
        }
    }

    /// The reciprocal; `None` for zero.
    pub fn recip(&self) -> Option<RatFunc> {
        RatFunc::new(self.den.clone(), self.num.clone())
    }

    /// `self / other`; `None` when `other` is zero.
    pub fn div(&self, other: &RatFunc) -> Option<RatFunc> {
        Some(self.mul(&other.recip()?))
    }

    /// An integer power; `None` for a negative power of zero.
    pub fn pow(&self, n: i32) -> Option<RatFunc> {
        let (num, den) = (
            self.num.pow(n.unsigned_abs()),
            self.den.pow(n.unsigned_abs()),
        );
        // A relation can make numerator and denominator share a factor
        // (`(x/abs(x))^2 = x^2/x^2`).
        let related = |p: &Poly| p.atoms().iter().any(|a| a.has_relation());
        let p = if n.unsigned_abs() > 1 && related(&self.den) {
            RatFunc::normalize(num, den)
        } else {
            RatFunc { num, den }
        };
        if n < 0 {
            p.recip()
        } else {
            Some(p)
        }
    }

    /// Multiplies by a number.
    pub fn scale(&self, k: &BigRational) -> RatFunc {
        RatFunc {
            num: self.num.scale(k),
            den: self.den.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sym(name: &str) -> Poly {
        Poly::atom(Rc::new(AtomKind::Sym(name.into())))
    }

    fn int(n: i64) -> Poly {
        Poly::constant(BigRational::from_integer(n.into()))
    }

    #[test]
    fn gcd_of_products_is_the_common_factor() {
        let (x, y, z) = (sym("x"), sym("y"), sym("z"));
        let common = x.mul(&y).add(&int(1)); // x*y + 1
        let a = common.mul(&x.add(&z));
        let b = common.mul(&y.sub(&z)).mul(&int(3));
        assert_eq!(a.gcd(&b), common);
        assert_eq!(x.add(&int(1)).gcd(&x.sub(&int(1))), Poly::one());
    }

    #[test]
    fn exact_division_fails_on_non_divisors() {
        let (x, y) = (sym("x"), sym("y"));
        let p = x.mul(&x).sub(&y.mul(&y));
        assert_eq!(p.div_exact(&x.add(&y)), Some(x.sub(&y)));
        assert_eq!(p.div_exact(&x.add(&int(1))), None);
    }

    #[test]
    fn surds_square_to_integers_and_leave_denominators() {
        let s2 = Poly::atom(Rc::new(AtomKind::Surd(2.into())));
        assert_eq!(s2.pow(3), s2.scale(&BigRational::from_integer(2.into())));
        // 1 / (1 + sqrt(2)) = sqrt(2) - 1
        let r = RatFunc::new(Poly::one(), s2.add(&int(1))).unwrap();
        assert_eq!(r, RatFunc::from_poly(s2.sub(&int(1))));
    }

    #[test]
    fn division_by_zero_is_refused() {
        assert_eq!(RatFunc::new(int(1), Poly::zero()), None);
        assert_eq!(RatFunc::zero().recip(), None);
        assert_eq!(RatFunc::zero().pow(-2), None);
    }
}
