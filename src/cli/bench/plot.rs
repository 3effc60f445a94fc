//! The distribution plot of the thesis' Figure 3.6: REG time per target, sorted, each bar
//! coloured (and labelled) by the expression's length in triples.
//!
//! One layout (a list of rectangles, lines and texts) has two back ends: SVG text written by
//! hand, and a PNG through a tiny rasteriser (axis-aligned rectangles and a 3×5 pixel font,
//! scaled) encoded by the `png` crate. No plotting crate: the figure is twenty shapes.

// Pixel arithmetic: coordinates are small floats rounded to pixels of an image of a few
// hundred pixels a side, so every float-to-integer cast is in range (and Rust's casts saturate).
#![allow(clippy::cast_possible_truncation)]

use std::fmt::Write as _;

/// One bar.
#[derive(Debug, Clone)]
pub(super) struct Bar {
    /// The target.
    pub label: String,
    /// Its time, in microseconds.
    pub micros: f64,
    /// Expression length (triples).
    pub length: usize,
    /// False when no expression refers to the target alone.
    pub success: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Rgb(u8, u8, u8);

impl Rgb {
    fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

const BLACK: Rgb = Rgb(0x22, 0x22, 0x22);
const GRID: Rgb = Rgb(0xdd, 0xdd, 0xdd);
const FAILED: Rgb = Rgb(0x99, 0x99, 0x99);
/// Okabe–Ito colours (colour-blind safe), by expression length 0 (named), 1, 2, …, 6+.
const LENGTH_COLOURS: [Rgb; 7] = [
    Rgb(0xcc, 0x79, 0xa7),
    Rgb(0xe6, 0x9f, 0x00),
    Rgb(0x56, 0xb4, 0xe9),
    Rgb(0x00, 0x9e, 0x73),
    Rgb(0xf0, 0xe4, 0x42),
    Rgb(0x00, 0x72, 0xb2),
    Rgb(0xd5, 0x5e, 0x00),
];

fn colour(b: &Bar) -> Rgb {
    if b.success {
        LENGTH_COLOURS[b.length.min(6)]
    } else {
        FAILED
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Anchor {
    Start,
    Middle,
    End,
}

#[derive(Debug, Clone)]
enum Shape {
    Rect {
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        fill: Rgb,
        title: Option<String>,
    },
    Text {
        x: f64,
        y: f64,
        size: f64,
        anchor: Anchor,
        text: String,
        fill: Rgb,
    },
}

/// A laid-out figure.
#[derive(Debug, Clone)]
pub(super) struct Figure {
    width: f64,
    height: f64,
    shapes: Vec<Shape>,
}

/// A "nice" axis step (1, 2 or 5 × 10ⁿ) for about `ticks` ticks up to `max`.
fn nice_step(max: f64, ticks: f64) -> f64 {
    let raw = (max / ticks).max(1e-9);
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// The label of the decade 10^k µs: `1 µs`, `100 µs`, `10 ms`, `1 s`.
fn decade_label(k: f64) -> String {
    let k = k as i32;
    match k {
        i32::MIN..=-1 => format!("{} µs", 10f64.powi(k)),
        0..=2 => format!("{} µs", 10i64.pow(k as u32)),
        3..=5 => format!("{} ms", 10i64.pow(k as u32 - 3)),
        _ => format!("{} s", 10i64.pow(k as u32 - 6)),
    }
}

fn format_tick(v: f64, unit_ms: bool) -> String {
    let v = if unit_ms { v / 1000.0 } else { v };
    if v == v.round() {
        format!("{v:.0}")
    } else if (v * 10.0) == (v * 10.0).round() {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// Lays out the figure: `bars` sorted by time, a title and a subtitle.
pub(super) fn figure(title: &str, subtitle: &str, bars: &[Bar]) -> Figure {
    let mut bars = bars.to_vec();
    bars.sort_by(|a, b| a.micros.total_cmp(&b.micros));
    let (left, top, plot_w, plot_h, legend_w) = (70.0, 64.0, 780.0, 330.0, 120.0);
    let width = left + plot_w + 20.0 + legend_w;
    let height = top + plot_h + 60.0;
    let mut shapes = Vec::new();
    let text = |x, y, size, anchor, t: &str| Shape::Text {
        x,
        y,
        size,
        anchor,
        text: t.to_string(),
        fill: BLACK,
    };
    shapes.push(text(left, 24.0, 15.0, Anchor::Start, title));
    shapes.push(text(left, 44.0, 10.0, Anchor::Start, subtitle));
    let max = bars.iter().map(|b| b.micros).fold(0.0, f64::max).max(1e-3);
    let median = bars.get(bars.len() / 2).map(|b| b.micros).unwrap_or(max);
    // A skewed distribution (the slowest target 30× the median or more) reads better on a
    // logarithmic axis.
    let log = median > 0.0 && max / median >= 30.0;
    let grid_line = |y: f64, label: String, shapes: &mut Vec<Shape>| {
        shapes.push(Shape::Rect {
            x: left,
            y: y - 0.5,
            w: plot_w,
            h: 1.0,
            fill: GRID,
            title: None,
        });
        shapes.push(text(left - 6.0, y + 3.5, 10.0, Anchor::End, &label));
    };
    let y_of: Box<dyn Fn(f64) -> f64> = if log {
        let lo = bars
            .iter()
            .map(|b| b.micros)
            .fold(f64::INFINITY, f64::min)
            .max(1e-3)
            .log10()
            .floor();
        let hi = max.log10().ceil().max(lo + 1.0);
        let mut k = lo;
        while k <= hi {
            let y = top + plot_h - (k - lo) / (hi - lo) * plot_h;
            grid_line(y, decade_label(k), &mut shapes);
            k += 1.0;
        }
        Box::new(move |v: f64| top + plot_h - (v.max(1e-3).log10() - lo) / (hi - lo) * plot_h)
    } else {
        let step = nice_step(max, 5.0);
        let top_value = (max / step).ceil() * step;
        let unit_ms = top_value >= 2000.0;
        let mut v = 0.0;
        while v <= top_value + step / 2.0 {
            grid_line(
                top + plot_h - v / top_value * plot_h,
                format_tick(v, unit_ms),
                &mut shapes,
            );
            v += step;
        }
        shapes.push(text(
            left - 6.0,
            top - 12.0,
            10.0,
            Anchor::End,
            if unit_ms { "ms" } else { "µs" },
        ));
        Box::new(move |v: f64| top + plot_h - v / top_value * plot_h)
    };
    if log {
        shapes.push(text(left - 6.0, top - 12.0, 10.0, Anchor::End, "log"));
    }
    let n = bars.len().max(1) as f64;
    let pitch = plot_w / n;
    let gap = if pitch >= 6.0 { 1.0 } else { 0.0 };
    for (i, b) in bars.iter().enumerate() {
        let x = left + i as f64 * pitch;
        let y = y_of(b.micros);
        shapes.push(Shape::Rect {
            x: x + gap / 2.0,
            y,
            w: (pitch - gap).max(1.0),
            h: (top + plot_h - y).max(1.0),
            fill: colour(b),
            title: Some(format!(
                "{}: {:.2} µs, {} triples{}",
                b.label,
                b.micros,
                b.length,
                if b.success { "" } else { ", failed" }
            )),
        });
        if pitch >= 8.0 {
            let mark = if b.success {
                b.length.to_string()
            } else {
                "x".to_string()
            };
            shapes.push(text(x + pitch / 2.0, y - 3.0, 10.0, Anchor::Middle, &mark));
        }
    }
    // axes
    shapes.push(Shape::Rect {
        x: left,
        y: top,
        w: 1.0,
        h: plot_h,
        fill: BLACK,
        title: None,
    });
    shapes.push(Shape::Rect {
        x: left,
        y: top + plot_h,
        w: plot_w,
        h: 1.0,
        fill: BLACK,
        title: None,
    });
    shapes.push(text(
        left + plot_w / 2.0,
        top + plot_h + 22.0,
        10.0,
        Anchor::Middle,
        &format!(
            "targets sorted by time (n = {}); the number on a bar is the expression length",
            bars.len()
        ),
    ));
    // legend
    let lx = left + plot_w + 20.0;
    shapes.push(text(lx, top + 4.0, 10.0, Anchor::Start, "length"));
    let mut lengths: Vec<usize> = bars
        .iter()
        .filter(|b| b.success)
        .map(|b| b.length.min(6))
        .collect();
    lengths.sort();
    lengths.dedup();
    let mut ly = top + 16.0;
    for l in lengths {
        shapes.push(Shape::Rect {
            x: lx,
            y: ly,
            w: 12.0,
            h: 12.0,
            fill: LENGTH_COLOURS[l],
            title: None,
        });
        let name = match l {
            0 => "named".to_string(),
            1 => "1 triple".to_string(),
            6 => "6+ triples".to_string(),
            l => format!("{l} triples"),
        };
        shapes.push(text(lx + 18.0, ly + 10.0, 10.0, Anchor::Start, &name));
        ly += 18.0;
    }
    if bars.iter().any(|b| !b.success) {
        shapes.push(Shape::Rect {
            x: lx,
            y: ly,
            w: 12.0,
            h: 12.0,
            fill: FAILED,
            title: None,
        });
        shapes.push(text(
            lx + 18.0,
            ly + 10.0,
            10.0,
            Anchor::Start,
            "failed (x)",
        ));
    }
    Figure {
        width,
        height,
        shapes,
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Figure {
    /// The figure as SVG.
    pub(super) fn svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#,
            w = self.width,
            h = self.height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        for shape in &self.shapes {
            match shape {
                Shape::Rect {
                    x,
                    y,
                    w,
                    h,
                    fill,
                    title,
                } => {
                    let _ = write!(
                        s,
                        r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{}""#,
                        fill.hex()
                    );
                    match title {
                        Some(t) => {
                            let _ = writeln!(s, "><title>{}</title></rect>", xml_escape(t));
                        }
                        None => {
                            let _ = writeln!(s, "/>");
                        }
                    }
                }
                Shape::Text {
                    x,
                    y,
                    size,
                    anchor,
                    text,
                    fill,
                } => {
                    let anchor = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    let _ = writeln!(
                        s,
                        r#"<text x="{x:.2}" y="{y:.2}" font-size="{size}" text-anchor="{anchor}" fill="{}">{}</text>"#,
                        fill.hex(),
                        xml_escape(text)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    /// The figure rasterised, as PNG bytes.
    pub(super) fn png(&self) -> Vec<u8> {
        let (w, h) = (self.width.ceil() as usize, self.height.ceil() as usize);
        let mut raster = Raster::new(w, h);
        for shape in &self.shapes {
            match shape {
                Shape::Rect {
                    x, y, w, h, fill, ..
                } => raster.rect(*x, *y, *w, *h, *fill),
                Shape::Text {
                    x,
                    y,
                    size,
                    anchor,
                    text,
                    fill,
                } => raster.text(*x, *y, *size, *anchor, text, *fill),
            }
        }
        raster.encode()
    }
}

struct Raster {
    w: usize,
    h: usize,
    pixels: Vec<u8>,
}

/// A 3×5 pixel font: each glyph is five rows of three bits (top row first).
const FONT: &[(char, [u8; 5])] = &[
    ('0', [0b111, 0b101, 0b101, 0b101, 0b111]),
    ('1', [0b010, 0b110, 0b010, 0b010, 0b111]),
    ('2', [0b111, 0b001, 0b111, 0b100, 0b111]),
    ('3', [0b111, 0b001, 0b011, 0b001, 0b111]),
    ('4', [0b101, 0b101, 0b111, 0b001, 0b001]),
    ('5', [0b111, 0b100, 0b111, 0b001, 0b111]),
    ('6', [0b111, 0b100, 0b111, 0b101, 0b111]),
    ('7', [0b111, 0b001, 0b010, 0b010, 0b010]),
    ('8', [0b111, 0b101, 0b111, 0b101, 0b111]),
    ('9', [0b111, 0b101, 0b111, 0b001, 0b111]),
    ('A', [0b010, 0b101, 0b111, 0b101, 0b101]),
    ('B', [0b110, 0b101, 0b110, 0b101, 0b110]),
    ('C', [0b011, 0b100, 0b100, 0b100, 0b011]),
    ('D', [0b110, 0b101, 0b101, 0b101, 0b110]),
    ('E', [0b111, 0b100, 0b110, 0b100, 0b111]),
    ('F', [0b111, 0b100, 0b110, 0b100, 0b100]),
    ('G', [0b011, 0b100, 0b101, 0b101, 0b011]),
    ('H', [0b101, 0b101, 0b111, 0b101, 0b101]),
    ('I', [0b111, 0b010, 0b010, 0b010, 0b111]),
    ('J', [0b001, 0b001, 0b001, 0b101, 0b010]),
    ('K', [0b101, 0b101, 0b110, 0b101, 0b101]),
    ('L', [0b100, 0b100, 0b100, 0b100, 0b111]),
    ('M', [0b101, 0b111, 0b111, 0b101, 0b101]),
    ('N', [0b110, 0b101, 0b101, 0b101, 0b101]),
    ('O', [0b010, 0b101, 0b101, 0b101, 0b010]),
    ('P', [0b110, 0b101, 0b110, 0b100, 0b100]),
    ('Q', [0b010, 0b101, 0b101, 0b110, 0b011]),
    ('R', [0b110, 0b101, 0b110, 0b101, 0b101]),
    ('S', [0b011, 0b100, 0b010, 0b001, 0b110]),
    ('T', [0b111, 0b010, 0b010, 0b010, 0b010]),
    ('U', [0b101, 0b101, 0b101, 0b101, 0b111]),
    ('V', [0b101, 0b101, 0b101, 0b101, 0b010]),
    ('W', [0b101, 0b101, 0b111, 0b111, 0b101]),
    ('X', [0b101, 0b101, 0b010, 0b101, 0b101]),
    ('Y', [0b101, 0b101, 0b010, 0b010, 0b010]),
    ('Z', [0b111, 0b001, 0b010, 0b100, 0b111]),
    ('.', [0b000, 0b000, 0b000, 0b000, 0b010]),
    (',', [0b000, 0b000, 0b000, 0b010, 0b100]),
    (':', [0b000, 0b010, 0b000, 0b010, 0b000]),
    (';', [0b000, 0b010, 0b000, 0b010, 0b100]),
    ('-', [0b000, 0b000, 0b111, 0b000, 0b000]),
    ('_', [0b000, 0b000, 0b000, 0b000, 0b111]),
    ('(', [0b001, 0b010, 0b010, 0b010, 0b001]),
    (')', [0b100, 0b010, 0b010, 0b010, 0b100]),
    ('/', [0b001, 0b001, 0b010, 0b100, 0b100]),
    ('=', [0b000, 0b111, 0b000, 0b111, 0b000]),
    ('+', [0b000, 0b010, 0b111, 0b010, 0b000]),
    ('%', [0b101, 0b001, 0b010, 0b100, 0b101]),
    ('×', [0b000, 0b101, 0b010, 0b101, 0b000]),
    ('µ', [0b000, 0b101, 0b101, 0b111, 0b100]),
    ('\'', [0b010, 0b010, 0b000, 0b000, 0b000]),
    ('–', [0b000, 0b000, 0b111, 0b000, 0b000]),
    (' ', [0; 5]),
];

const UNKNOWN: [u8; 5] = [0b111, 0b001, 0b010, 0b000, 0b010];

fn glyph(c: char) -> [u8; 5] {
    let find = |c: char| FONT.iter().find(|(g, _)| *g == c).map(|(_, rows)| *rows);
    find(c)
        .or_else(|| c.to_uppercase().next().and_then(find))
        .unwrap_or(UNKNOWN)
}

impl Raster {
    fn new(w: usize, h: usize) -> Raster {
        Raster {
            w,
            h,
            pixels: vec![255; w * h * 3],
        }
    }

    fn set(&mut self, x: i64, y: i64, c: Rgb) {
        if x < 0 || y < 0 || x as usize >= self.w || y as usize >= self.h {
            return;
        }
        let i = (y as usize * self.w + x as usize) * 3;
        self.pixels[i..i + 3].copy_from_slice(&[c.0, c.1, c.2]);
    }

    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, c: Rgb) {
        let (x0, y0) = (x.round() as i64, y.round() as i64);
        let (x1, y1) = (
            ((x + w).round() as i64).max(x0 + 1),
            ((y + h).round() as i64).max(y0 + 1),
        );
        for yy in y0..y1 {
            for xx in x0..x1 {
                self.set(xx, yy, c);
            }
        }
    }

    /// Text with its baseline at `y`; `size` is the SVG font size (the 5-pixel glyphs are
    /// scaled to a fifth of it: 10 → 2, 15 → 3).
    fn text(&mut self, x: f64, y: f64, size: f64, anchor: Anchor, text: &str, c: Rgb) {
        let scale = ((size / 5.0).round() as i64).max(1);
        let advance = 4 * scale;
        let width = text.chars().count() as i64 * advance - scale;
        let x0 = match anchor {
            Anchor::Start => x.round() as i64,
            Anchor::Middle => x.round() as i64 - width / 2,
            Anchor::End => x.round() as i64 - width,
        };
        let y0 = y.round() as i64 - 5 * scale;
        for (i, ch) in text.chars().enumerate() {
            let rows = glyph(ch);
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..3 {
                    if bits & (0b100 >> col) != 0 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                self.set(
                                    x0 + i as i64 * advance + col * scale + dx,
                                    y0 + r as i64 * scale + dy,
                                    c,
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    fn encode(&self) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.w as u32, self.h as u32);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut writer = enc.write_header().expect("PNG header into memory");
            writer
                .write_image_data(&self.pixels)
                .expect("PNG data into memory");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_nice() {
        assert_eq!(nice_step(100.0, 5.0), 20.0);
        assert_eq!(nice_step(7.0, 5.0), 2.0);
        assert_eq!(nice_step(4300.0, 5.0), 1000.0);
    }

    #[test]
    fn both_back_ends_draw_every_bar() {
        let bars: Vec<Bar> = (0..5)
            .map(|i| Bar {
                label: format!("t{i}"),
                micros: 1.0 + i as f64,
                length: i,
                success: i != 4,
            })
            .collect();
        let f = figure("title", "sub", &bars);
        let svg = f.svg();
        assert_eq!(svg.matches("<title>").count(), 5);
        let png = f.png();
        assert_eq!(&png[1..4], b"PNG");
    }
}
