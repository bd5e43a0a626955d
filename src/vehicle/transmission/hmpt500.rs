//! The HMPT500-3 reconstruction used for the Bradley (data in `vehicles/bradley-m2a2.toml`).
//!
//! The real gear train is not public. This one [@est-hmpt-topology] satisfies every public fact
//! of the HMPT500 family ([@hmpt-range-paths], [@hmpt-ranges], [@hmpt-architecture]) and has, like the source paper's full model,
//! 22 unknown speeds: six planetary sets x 3 members + two HSUs x 2 shafts.
//!
//! ```text
//!  input ─┬─ 47:47 ─► HL.pump ══(stroke e_L)══ HL.motor ─┬─ 37:74 ─► L.sun ┐
//!         │                                               └─ 31:36 ─► D.sun │      L (k=2)
//!         ├─ 47:47 ─► HR.pump ══(stroke e_R)══ HR.motor ─┬─ 37:74 ─► R.sun │  carrier ─► left final drive 4:1
//!         │                                               └─ 31:36 ─► D.carrier
//!         │                    D (double pinion, ring/sun 2):  D.ring = (D.sun + D.carrier)/2
//!         │                                 │
//!         │                 ┌───────────────┴──────────────┐
//!         │               2.sun                          4.sun
//!         ├─────────► 3.sun      3 (k=77/31)   4.ring ◄── 31:36 x 44:28 ── input
//!         │            3.ring ── B2 (range 2)
//!         │            3.carrier ═ 2.carrier   2 (k=2)     4 (k=3.5)
//!         │                        2.ring ═══ ring shaft ═══ 4.carrier via K3 (range 3)
//!         │                                     │  B1 holds it (range 1, reverse, pivot)
//!         │                         L.ring ═════╧═════ R.ring
//! ```
//!
//! Each public fact below is [@hmpt-range-paths] unless marked.
//!
//! | choice | public fact it meets |
//! |---|---|
//! | each HSU drives its own output planetary's sun; outputs on the carriers | EP 0 004 427 abstract: each HSU independently drives its output shaft through an output planetary |
//! | B1 holds the ring shaft in range 1 | "in range 1 the ring gears of both output planetaries are held stationary by brakes": 100 % hydrostatic |
//! | D, a double-pinion set with ring/sun = 2, averages the motors; its ring feeds set 2's sun | "an average of the two HSU speeds is taken from a planetary and drives the sun of a range planetary"; the paper's eq. 1-3 [@paper-averager] |
//! | set 3 (input on the sun, ring braked by B2) drives set 2's carrier | "the range planetary's carrier is driven by the carrier of a reduction planetary fed from the input (its ring held by a brake)" |
//! | set 2's ring drives the output rings | "the combined output drives the ring gears of the left and right output planetaries" |
//! | K3 ties set 4's carrier (input on its ring, averaged HSU on its sun) to the ring shaft | "a different speed is applied to the ring gears" in range 3 |
//! | g_d = (1+k2)/(1+k3) = 31/36 | synchronous 1-2 shift: set 3's ring is at rest at `e = +1` in range 1 |
//! | g4 = g_d (2+k4)/k4 | synchronous 2-3 shift: set 4's carrier equals the ring shaft at `e = -1` in range 2 |
//! | 37:74 motor-to-sun, FD 4:1, r = 0.27 m | range ends near 11, 27 and 66 km/h at 2600 rpm [@est-range-speeds] |
//! | HSU 220 cc/rev, stroke to 1.25 | sizing [@est-hsu-displacement]; steering authority reserved at the range ends [@est-hsu-stroke] |
//!
//! Steering: `e_L = e_avg - d`, `e_R = e_avg + d`. The averager removes `d` from the ring shaft,
//! so the output speed difference is `2 d g_s w_e / (1 + k)` in every range and pivot steer
//! (range 1, `e_avg = 0`) gives equal and opposite sprocket speeds.
//!
//! The reduced straight-line relations [@drv-reduced-model] (left and right lumped, no steering) are what
//! the full network must reproduce: per side `w_o = (g_s w_m + k w_r) / (1 + k)` and the ring
//! shaft `w_r = a_r w_e + b_r w_m` with, for range-end ratios `s_i = V_i / (r w_e)`,
//! `g_s g_p = FD s1 (1+k)`, `a2 = -b2 g_p = FD (1+k)(s1+s2)/(2k)`, `a3 = FD (1+k)(s3+s2)/(2k)`,
//! `b3 g_p = FD (1+k)(s3 - 2 s1 - s2)/(2k)`. [`ReducedModel`] evaluates them; the tests check the
//! network against them in every range.

/// The reduced (lumped, straight-line) model [@drv-reduced-model].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedModel {
    /// Output planetary ring/sun ratio `k`.
    pub k: f64,
    /// Final drive ratio.
    pub final_drive: f64,
    /// Pump-to-input ratio `g_p`.
    pub g_p: f64,
    /// Range-end speed ratios `s_i = V_end,i / (r_sprocket w_e)` for ranges 1, 2, 3.
    pub s: [f64; 3],
}

impl ReducedModel {
    /// Motor-to-sun ratio `g_hs`.
    pub fn g_hs(&self) -> f64 {
        self.final_drive * self.s[0] * (1.0 + self.k) / self.g_p
    }

    /// Ring-shaft coefficients `(a_r, b_r)` of range `i` (0-based: ranges 1, 2, 3).
    pub fn ring_coefficients(&self, i: usize) -> (f64, f64) {
        let c = self.final_drive * (1.0 + self.k) / (2.0 * self.k);
        let [s1, s2, s3] = self.s;
        match i {
            0 => (0.0, 0.0),
            1 => (c * (s1 + s2), -c * (s1 + s2) / self.g_p),
            _ => (c * (s3 + s2), c * (s3 - 2.0 * s1 - s2) / self.g_p),
        }
    }

    /// Output member speed per input speed in range `i` at stroke `e` (motor speed `e g_p w_e`).
    pub fn output_ratio(&self, i: usize, e: f64) -> f64 {
        let (a, b) = self.ring_coefficients(i);
        let wm = e * self.g_p;
        let wr = a + b * wm;
        (self.g_hs() * wm + self.k * wr) / (1.0 + self.k)
    }
}
