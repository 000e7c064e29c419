//! C3D motion-capture files (the C3D.ORG format): 3-D points, analog channels, events.
//!
//! limbkit reads C3D itself rather than through the `c3dio` crate: c3dio 0.8.0 panics on
//! malformed input at several places (subtraction overflow when header byte 0 is 0 or the data
//! start block is 0 or 1 in `C3d::from_bytes`; `last_frame − first_frame` underflow and a
//! division by a zero frame size in `Points::calc_num_frames`; unchecked slices in
//! `Analog::parse_analog`), and a gait tool must answer a corrupt file with a message. This
//! reader checks every offset and size against the bytes present (fuzzed: `fuzz/`).
//!
//! What is read:
//! * header: parameter block, data start block, first/last frame, analog samples per frame,
//!   scale (negative = float data), frame rate; processor type (Intel, DEC, MIPS) from the
//!   parameter section;
//! * parameters: `POINT:USED, LABELS, UNITS, SCALE, RATE, FRAMES, Y_SCREEN`,
//!   `ANALOG:USED, LABELS, UNITS, SCALE, OFFSET, GEN_SCALE, RATE`, `EVENT:USED, TIMES, LABELS,
//!   CONTEXTS`;
//! * data: per frame, each point's x, y, z (scaled; a negative residual word or a non-finite
//!   coordinate marks the sample missing) and the analog samples, converted as
//!   (raw − offset) · scale · gen_scale.
//!
//! Channels of the [`Recording`]: `LABEL_x`, `LABEL_y`, `LABEL_z` per point (unit
//! `POINT:UNITS`, default mm) and one per analog channel at the point rate (the mean of its
//! samples within each frame). Time of frame k (0-based) is k / rate; events (`Foot Strike`,
//! `Foot Off` with context `Right`/`Left`) are on the same axis (C3D event times count from
//! the first frame at 0 s). No equation of the seed papers is implemented here.

use super::text::perr;
use crate::gait::error::GaitError;
use crate::gait::recording::{Channel, Event, EventKind, Recording, Side};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Proc {
    Intel,
    Dec,
    Mips,
}

struct Bytes<'a> {
    b: &'a [u8],
    p: Proc,
}

impl Bytes<'_> {
    fn u8(&self, at: usize) -> Option<u8> {
        self.b.get(at).copied()
    }
    fn i16(&self, at: usize) -> Option<i16> {
        let s = self.b.get(at..at.checked_add(2)?)?;
        Some(match self.p {
            Proc::Mips => i16::from_be_bytes([s[0], s[1]]),
            _ => i16::from_le_bytes([s[0], s[1]]),
        })
    }
    fn u16(&self, at: usize) -> Option<u16> {
        self.i16(at).map(|v| v as u16)
    }
    fn f32(&self, at: usize) -> Option<f32> {
        let s = self.b.get(at..at.checked_add(4)?)?;
        Some(match self.p {
            Proc::Intel => f32::from_le_bytes([s[0], s[1], s[2], s[3]]),
            Proc::Mips => f32::from_be_bytes([s[0], s[1], s[2], s[3]]),
            // DEC F-float: 16-bit words swapped relative to IEEE, exponent bias 2 higher.
            Proc::Dec => f32::from_le_bytes([s[2], s[3], s[0], s[1]]) / 4.0,
        })
    }
}

/// A parameter's data as read.
#[derive(Debug, Clone)]
struct Param {
    group: String,
    name: String,
    kind: i8,
    dims: Vec<usize>,
    data: Vec<u8>,
}

impl Param {
    fn ints(&self, b: &Bytes<'_>) -> Vec<i64> {
        let rd = Bytes {
            b: &self.data,
            p: b.p,
        };
        match self.kind {
            1 => self.data.iter().map(|&v| i64::from(v)).collect(),
            2 => (0..self.data.len() / 2)
                .filter_map(|k| rd.i16(2 * k).map(i64::from))
                .collect(),
            4 => (0..self.data.len() / 4)
                .filter_map(|k| rd.f32(4 * k).map(|v| v as i64))
                .collect(),
            _ => Vec::new(),
        }
    }
    fn floats(&self, b: &Bytes<'_>) -> Vec<f64> {
        let rd = Bytes {
            b: &self.data,
            p: b.p,
        };
        match self.kind {
            4 => (0..self.data.len() / 4)
                .filter_map(|k| rd.f32(4 * k).map(f64::from))
                .collect(),
            2 => (0..self.data.len() / 2)
                .filter_map(|k| rd.i16(2 * k).map(f64::from))
                .collect(),
            1 => self.data.iter().map(|&v| f64::from(v)).collect(),
            _ => Vec::new(),
        }
    }
    fn strings(&self) -> Vec<String> {
        if self.kind != -1 {
            return Vec::new();
        }
        let width = self.dims.first().copied().unwrap_or(self.data.len()).max(1);
        if self.dims.len() <= 1 {
            return vec![latin1(&self.data)];
        }
        self.data.chunks(width).map(latin1).collect()
    }
}

fn latin1(b: &[u8]) -> String {
    b.iter()
        .map(|&c| if c == 0 { ' ' } else { char::from(c) })
        .collect::<String>()
        .trim()
        .to_string()
}

/// Largest number of frames × channels limbkit will allocate for (guards against absurd
/// headers in corrupt files; about 1.6 GB of f64 … far above any gait trial).
const MAX_VALUES: usize = 200_000_000;

/// Reads a C3D file.
///
/// # Errors
/// [`GaitError::Parse`] naming what is inconsistent (header, parameter section, data size,
/// point rate); [`GaitError::Time`] from [`Recording::new`].
pub fn read(bytes: &[u8], name: &str) -> Result<Recording, GaitError> {
    let err = |loc: &str, reason: String| perr(name, format!("C3D {loc}"), reason);
    let h = Header::read(bytes, &err)?;
    let b = Bytes {
        b: bytes,
        p: h.proc,
    };
    let params = parse_params(&b, h.pstart + 4, h.dstart.min(bytes.len()))
        .map_err(|reason| err("parameter section", reason))?;
    let find = |g: &str, n: &str| {
        params
            .iter()
            .find(|q| q.group.eq_ignore_ascii_case(g) && q.name.eq_ignore_ascii_case(n))
    };
    let l = Layout::of(&h, &b, &find, &err)?;
    let mut channels = read_frames(&b, &h, &l, &find);
    // Keep the first occurrence of a duplicated label.
    let mut seen = std::collections::HashSet::new();
    channels.retain(|c| seen.insert(c.label.clone()));

    let events = read_events(&b, &find);
    let time: Vec<f64> = (0..l.n_frames).map(|k| k as f64 / l.rate).collect();
    let mut rec = Recording::new(name, "frame time", time, channels, events)?;
    rec.vertical_axis = 2;
    Ok(rec)
}

/// The message builder of [`read`]: location within the file, reason.
type Err<'a> = dyn Fn(&str, String) -> GaitError + 'a;

/// A parameter lookup by group and name.
type Find<'p> = dyn Fn(&str, &str) -> Option<&'p Param> + 'p;

/// What the 512-byte header block says, checked against the bytes present.
struct Header {
    proc: Proc,
    pstart: usize,
    dstart: usize,
    points: usize,
    analog_per_frame: usize,
    first_frame: usize,
    last_frame: usize,
    scale: f32,
    rate: f32,
}

impl Header {
    fn read(bytes: &[u8], err: &Err<'_>) -> Result<Self, GaitError> {
        if bytes.len() < 512 {
            return Err(err(
                "header",
                format!(
                    "{} bytes; a C3D file has at least one 512-byte header block",
                    bytes.len()
                ),
            ));
        }
        if bytes[1] != 0x50 {
            return Err(err(
                "header",
                "byte 2 is not 0x50: not a C3D file".to_string(),
            ));
        }
        let pblock = usize::from(bytes[0]);
        if pblock < 2 {
            return Err(err(
                "header",
                format!("parameter section starts at block {pblock}; it must be 2 or later"),
            ));
        }
        let pstart = (pblock - 1) * 512;
        if bytes.len() < pstart + 4 {
            return Err(err(
                "parameter section",
                format!("starts at byte {pstart}, beyond the end of the file (truncated?)"),
            ));
        }
        let p = match bytes[pstart + 3] {
            84 => Proc::Intel,
            85 => Proc::Dec,
            86 => Proc::Mips,
            other => {
                return Err(err(
                    "parameter section",
                    format!("unknown processor type {other} (84 Intel, 85 DEC, 86 MIPS)"),
                ));
            }
        };
        let b = Bytes { b: bytes, p };
        let h = |word: usize| b.u16(2 * (word - 1)).unwrap_or(0);
        let data_block = usize::from(h(9));
        if data_block <= pblock {
            return Err(err(
                "header",
                format!(
                    "data section block {data_block} is not after the parameter block {pblock}"
                ),
            ));
        }
        let dstart = (data_block - 1) * 512;
        let param_blocks = usize::from(bytes[pstart + 2]);
        if param_blocks == 0 || pstart + param_blocks * 512 > dstart {
            return Err(err(
                "parameter section",
                format!(
                    "parameter block count {param_blocks} (byte 3 of block {pblock}): it must be at least 1 and end before the data section at block {data_block}"
                ),
            ));
        }
        if bytes.len() < pstart + param_blocks * 512 {
            return Err(err(
                "parameter section",
                format!(
                    "{param_blocks} parameter blocks from byte {pstart} run past the end of the file ({} bytes; truncated?)",
                    bytes.len()
                ),
            ));
        }
        let rate = b.f32(20).unwrap_or(f32::NAN);
        if !(rate.is_finite() && rate > 0.0) {
            return Err(err(
                "header",
                format!("frame rate (words 11-12) {rate} Hz: it must be finite and positive"),
            ));
        }
        let first_frame = usize::from(h(4));
        if first_frame == 0 {
            return Err(err(
                "header",
                "first frame (word 4) is 0; C3D frames count from 1".to_string(),
            ));
        }
        if bytes.len() < dstart {
            return Err(err(
                "data section",
                format!(
                    "starts at byte {dstart}, beyond the end of the file ({} bytes; truncated?)",
                    bytes.len()
                ),
            ));
        }
        Ok(Self {
            proc: p,
            pstart,
            dstart,
            points: usize::from(h(2)),
            analog_per_frame: usize::from(h(3)),
            first_frame,
            last_frame: usize::from(h(5)),
            scale: b.f32(12).unwrap_or(1.0),
            rate,
        })
    }
}

/// The data section's layout from the parameters (falling back on the header), checked
/// against the bytes present.
struct Layout {
    n_points: usize,
    is_float: bool,
    scale: f64,
    rate: f64,
    n_analog: usize,
    per_frame: usize,
    word: usize,
    frame_bytes: usize,
    n_frames: usize,
}

impl Layout {
    fn of(h: &Header, b: &Bytes<'_>, find: &Find<'_>, err: &Err<'_>) -> Result<Self, GaitError> {
        let int = |g: &str, n: &str| find(g, n).and_then(|q| q.ints(b).first().copied());
        let float = |g: &str, n: &str| find(g, n).and_then(|q| q.floats(b).first().copied());
        let n_points = match int("POINT", "USED") {
            Some(v) if v < 0 || v as usize != h.points => {
                return Err(err(
                    "header",
                    format!(
                        "point count (word 2) {} differs from POINT:USED {v}",
                        h.points
                    ),
                ));
            }
            Some(v) => v as usize,
            None => h.points,
        };
        let scale = float("POINT", "SCALE").unwrap_or(f64::from(h.scale));
        let is_float = scale < 0.0;
        let scale = scale.abs();
        let rate = float("POINT", "RATE").unwrap_or(f64::from(h.rate));
        if !(rate.is_finite() && rate > 0.0) {
            return Err(err(
                "parameters",
                format!("point rate {rate} Hz is not positive"),
            ));
        }
        let n_analog = int("ANALOG", "USED").map_or(0, |v| v.max(0) as usize);
        let analog_rate = float("ANALOG", "RATE").unwrap_or(rate);
        let per_frame = Self::analog_per_frame(h, n_analog, analog_rate, rate, err)?;
        let word = if is_float { 4 } else { 2 };
        let frame_bytes = n_points * 4 * word + n_analog * per_frame * word;
        if frame_bytes == 0 {
            return Err(err(
                "header",
                "no points and no analog channels".to_string(),
            ));
        }
        let param_frames = int("POINT", "FRAMES").map(|v| (v as u16) as usize);
        // The header's last frame is a 16-bit word: a longer trial wraps it, and then
        // POINT:FRAMES gives the count.
        let header_frames = if h.last_frame >= h.first_frame {
            h.last_frame - h.first_frame + 1
        } else if param_frames.is_some_and(|f| f + h.first_frame > usize::from(u16::MAX)) {
            0
        } else {
            return Err(err(
                "header",
                format!(
                    "last frame (word 5) {} is before the first frame (word 4) {}",
                    h.last_frame, h.first_frame
                ),
            ));
        };
        let n_frames = match param_frames {
            Some(f) if f > header_frames => f,
            _ => header_frames,
        };
        let available = (b.b.len() - h.dstart) / frame_bytes;
        if n_frames == 0 {
            return Err(err("header", "no frames".to_string()));
        }
        if available < n_frames {
            return Err(err(
                "data section",
                format!(
                    "{available} complete frames of {frame_bytes} bytes, the header says {n_frames} (truncated file?)"
                ),
            ));
        }
        if n_frames.saturating_mul(3 * n_points + n_analog) > MAX_VALUES {
            return Err(err(
                "header",
                format!("{n_frames} frames × {n_points} points is too large"),
            ));
        }
        Ok(Self {
            n_points,
            is_float,
            scale,
            rate,
            n_analog,
            per_frame,
            word,
            frame_bytes,
            n_frames,
        })
    }

    /// Analog samples per channel and frame: from the header, else the ratio of the rates.
    fn analog_per_frame(
        h: &Header,
        n_analog: usize,
        analog_rate: f64,
        rate: f64,
        err: &Err<'_>,
    ) -> Result<usize, GaitError> {
        if n_analog == 0 {
            return Ok(0);
        }
        let header_analog_per_frame = h.analog_per_frame;
        if header_analog_per_frame > 0 {
            if header_analog_per_frame % n_analog != 0 {
                return Err(err(
                    "header",
                    format!(
                        "{header_analog_per_frame} analog samples per frame do not divide among {n_analog} channels"
                    ),
                ));
            }
            return Ok(header_analog_per_frame / n_analog);
        }
        let r = (analog_rate / rate).round();
        if !(r.is_finite() && (1.0..=1000.0).contains(&r)) {
            return Err(err(
                "parameters",
                format!(
                    "analog rate {analog_rate} Hz is not a multiple of the point rate {rate} Hz"
                ),
            ));
        }
        Ok(r as usize)
    }
}

/// The points (x, y, z each; a negative residual word or a non-finite coordinate marks a
/// sample missing) and analog channels (the mean of each frame's samples, (raw − offset) ·
/// scale · gen_scale) of every frame, as channels in file order.
fn read_frames(b: &Bytes<'_>, h: &Header, l: &Layout, find: &Find<'_>) -> Vec<Channel> {
    let strings = |g: &str, n: &str| find(g, n).map(Param::strings).unwrap_or_default();
    let (n_frames, word, scale, n_analog, per_frame) =
        (l.n_frames, l.word, l.scale, l.n_analog, l.per_frame);
    let mut pts: Vec<[Vec<f64>; 3]> = (0..l.n_points)
        .map(|_| {
            [
                Vec::with_capacity(n_frames),
                Vec::with_capacity(n_frames),
                Vec::with_capacity(n_frames),
            ]
        })
        .collect();
    let a_scales = find("ANALOG", "SCALE")
        .map(|q| q.floats(b))
        .unwrap_or_default();
    let a_offsets = find("ANALOG", "OFFSET")
        .map(|q| q.ints(b))
        .unwrap_or_default();
    let gen_scale = find("ANALOG", "GEN_SCALE")
        .and_then(|q| q.floats(b).first().copied())
        .unwrap_or(1.0);
    let mut analog: Vec<Vec<f64>> = (0..n_analog)
        .map(|_| Vec::with_capacity(n_frames))
        .collect();
    for f in 0..n_frames {
        let base = h.dstart + f * l.frame_bytes;
        for (i, pt) in pts.iter_mut().enumerate() {
            let at = base + i * 4 * word;
            let (xyz, residual) = if l.is_float {
                let v: Vec<f64> = (0..4)
                    .map(|k| f64::from(b.f32(at + 4 * k).unwrap_or(f32::NAN)))
                    .collect();
                ([v[0], v[1], v[2]], v[3])
            } else {
                let v: Vec<f64> = (0..4)
                    .map(|k| {
                        f64::from(b.i16(at + 2 * k).unwrap_or(-1)) * if k < 3 { scale } else { 1.0 }
                    })
                    .collect();
                ([v[0], v[1], v[2]], v[3])
            };
            let missing = residual < 0.0 || xyz.iter().any(|c| !c.is_finite());
            for k in 0..3 {
                pt[k].push(if missing { f64::NAN } else { xyz[k] });
            }
        }
        let abase = base + l.n_points * 4 * word;
        for (c, ch) in analog.iter_mut().enumerate() {
            let mut sum = 0.0;
            for s in 0..per_frame {
                let at = abase + (s * n_analog + c) * word;
                let raw = if l.is_float {
                    f64::from(b.f32(at).unwrap_or(f32::NAN))
                } else {
                    f64::from(b.i16(at).unwrap_or(0))
                };
                let off = a_offsets.get(c).copied().unwrap_or(0) as f64;
                let sc = a_scales.get(c).copied().unwrap_or(1.0);
                sum += (raw - off) * sc * gen_scale;
            }
            ch.push(sum / per_frame as f64);
        }
    }
    let unit = strings("POINT", "UNITS")
        .into_iter()
        .next()
        .filter(|u| !u.is_empty())
        .unwrap_or_else(|| "mm".to_string());
    channels(
        pts,
        &strings("POINT", "LABELS"),
        &unit,
        analog,
        &strings("ANALOG", "LABELS"),
        &strings("ANALOG", "UNITS"),
    )
}

/// `LABEL_x`, `LABEL_y`, `LABEL_z` per point (unit `unit`), then one channel per analog
/// channel; unnamed ones are `POINTk` / `ANALOGk`.
fn channels(
    pts: Vec<[Vec<f64>; 3]>,
    labels: &[String],
    unit: &str,
    analog: Vec<Vec<f64>>,
    a_labels: &[String],
    a_units: &[String],
) -> Vec<Channel> {
    let mut channels = Vec::with_capacity(3 * pts.len() + analog.len());
    for (i, pt) in pts.into_iter().enumerate() {
        let l = labels
            .get(i)
            .filter(|s| !s.is_empty())
            .cloned()
            .unwrap_or_else(|| format!("POINT{}", i + 1));
        for (k, v) in pt.into_iter().enumerate() {
            let axis = ["x", "y", "z"][k];
            channels.push(Channel {
                name: format!("{l}_{axis}"),
                label: format!("{l}_{axis}"),
                unit: Some(unit.to_string()),
                values: v,
            });
        }
    }
    for (c, v) in analog.into_iter().enumerate() {
        let l = a_labels
            .get(c)
            .filter(|s| !s.is_empty())
            .cloned()
            .unwrap_or_else(|| format!("ANALOG{}", c + 1));
        channels.push(Channel {
            name: l.clone(),
            label: l,
            unit: a_units.get(c).filter(|u| !u.is_empty()).cloned(),
            values: v,
        });
    }
    channels
}

fn read_events<'a>(b: &Bytes<'_>, find: &dyn Fn(&str, &str) -> Option<&'a Param>) -> Vec<Event> {
    let Some(times) = find("EVENT", "TIMES").map(|q| q.floats(b)) else {
        return Vec::new();
    };
    let labels = find("EVENT", "LABELS")
        .map(Param::strings)
        .unwrap_or_default();
    let contexts = find("EVENT", "CONTEXTS")
        .map(Param::strings)
        .unwrap_or_default();
    let used = find("EVENT", "USED")
        .and_then(|q| q.ints(b).first().copied())
        .map_or(labels.len(), |v| v.max(0) as usize);
    let mut out = Vec::new();
    for (k, label) in labels.iter().enumerate().take(used) {
        let (Some(&m), Some(&s)) = (times.get(2 * k), times.get(2 * k + 1)) else {
            break;
        };
        let l = label.to_ascii_lowercase();
        let kind = if l.contains("strike") || l.contains("contact") {
            EventKind::HeelStrike
        } else if l.contains("off") {
            EventKind::ToeOff
        } else {
            continue;
        };
        let side = match contexts.get(k).map(|c| c.to_ascii_lowercase()) {
            Some(c) if c.starts_with("right") => Some(Side::Right),
            Some(c) if c.starts_with("left") => Some(Side::Left),
            _ => None,
        };
        let t = 60.0 * m + s;
        if t.is_finite() {
            out.push(Event {
                side,
                kind,
                time_s: t,
            });
        }
    }
    out
}

fn parse_params(b: &Bytes<'_>, start: usize, end: usize) -> Result<Vec<Param>, String> {
    let mut groups: Vec<(i8, String)> = Vec::new();
    let mut raw: Vec<(i8, Param)> = Vec::new();
    let mut at = start;
    let mut count = 0usize;
    while at + 2 <= end {
        count += 1;
        if count > 100_000 {
            return Err("more than 100000 parameter records".into());
        }
        let nchars = b.u8(at).ok_or("record past the end")? as i8;
        let id = b.u8(at + 1).ok_or("record past the end")? as i8;
        let len = usize::from(nchars.unsigned_abs());
        if len == 0 || id == 0 {
            break;
        }
        let name_end = at + 2 + len;
        if name_end + 2 > end {
            return Err(format!(
                "record at byte {at} runs past the parameter section"
            ));
        }
        let pname = latin1(&b.b[at + 2..name_end]);
        let off_at = name_end;
        let offset = b.i16(off_at).ok_or("record past the end")?;
        let mut q = off_at + 2;
        if id < 0 {
            groups.push((-id, pname));
        } else {
            let kind = b.u8(q).ok_or("record past the end")? as i8;
            let ndims = usize::from(b.u8(q + 1).ok_or("record past the end")?);
            q += 2;
            let mut dims = Vec::with_capacity(ndims);
            for _ in 0..ndims {
                dims.push(usize::from(b.u8(q).ok_or("record past the end")?));
                q += 1;
            }
            let elem: usize = match kind {
                -1 | 1 => 1,
                2 => 2,
                4 => 4,
                other => return Err(format!("parameter {pname}: unknown data type {other}")),
            };
            let n = dims
                .iter()
                .try_fold(elem, |acc, &d| acc.checked_mul(d))
                .filter(|&n| q.checked_add(n).is_some_and(|e| e <= end))
                .ok_or_else(|| {
                    format!(
                        "parameter {pname}: its data runs past the parameter section (truncated?)"
                    )
                })?;
            if q + n > end {
                return Err(format!(
                    "parameter {pname}: its data runs past the parameter section (truncated?)"
                ));
            }
            let data = b.b[q..q + n].to_vec();
            raw.push((
                id,
                Param {
                    group: String::new(),
                    name: pname,
                    kind,
                    dims,
                    data,
                },
            ));
        }
        if offset <= 0 {
            break;
        }
        at = off_at + offset as usize;
    }
    Ok(raw
        .into_iter()
        .filter_map(|(id, mut p)| {
            let g = groups.iter().find(|(gid, _)| *gid == id)?;
            p.group = g.1.clone();
            Some(p)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_or_foreign_bytes_are_errors() {
        assert!(read(&[], "x.c3d").is_err());
        assert!(
            read(&[0u8; 600], "x.c3d")
                .unwrap_err()
                .to_string()
                .contains("0x50")
        );
        let mut h = vec![0u8; 1024];
        h[1] = 0x50;
        assert!(
            read(&h, "x.c3d")
                .unwrap_err()
                .to_string()
                .contains("block 0")
        );
        h[0] = 2;
        assert!(
            read(&h, "x.c3d")
                .unwrap_err()
                .to_string()
                .contains("processor")
        );
    }

    /// The fuzz seed (Intel, 6 points, 1 analog channel, frames 1–301 at 100 Hz, 2 parameter
    /// blocks from block 2, data from block 4), mutated: each lie is refused naming its field.
    #[test]
    fn header_lies_are_refused_naming_the_field() {
        let seed: &[u8] = include_bytes!("../../../../../fuzz/seeds/c3d_reader/rawdata.c3d");
        assert!(read(seed, "ok.c3d").is_ok());
        let word = |b: &mut Vec<u8>, w: usize, v: u16| {
            b[2 * (w - 1)..2 * w].copy_from_slice(&v.to_le_bytes());
        };
        type Edit = Box<dyn Fn(&mut Vec<u8>)>;
        let cases: Vec<(Edit, &str)> = vec![
            (
                Box::new(|b| b[20..24].copy_from_slice(&0f32.to_le_bytes())),
                "frame rate",
            ),
            (
                Box::new(|b| b[20..24].copy_from_slice(&f32::NAN.to_le_bytes())),
                "frame rate",
            ),
            (
                Box::new(|b| b[20..24].copy_from_slice(&(-100f32).to_le_bytes())),
                "frame rate",
            ),
            (Box::new(move |b| word(b, 4, 0)), "first frame"),
            (Box::new(move |b| word(b, 4, 400)), "last frame"),
            (Box::new(move |b| word(b, 5, 0)), "last frame"),
            (Box::new(move |b| word(b, 2, 60)), "point count"),
            (Box::new(|b| b[512 + 2] = 0), "parameter block count"),
            (Box::new(|b| b[512 + 2] = 9), "parameter block count"),
            (Box::new(|b| b.truncate(20_000)), "truncated"),
            (Box::new(|b| b.truncate(1000)), "truncated"),
        ];
        for (k, (mutate, field)) in cases.iter().enumerate() {
            let mut b = seed.to_vec();
            mutate(&mut b);
            let e = read(&b, "x.c3d").expect_err(&format!("case {k} must be refused"));
            assert!(e.to_string().contains(field), "case {k}: {e}");
        }
    }
}
