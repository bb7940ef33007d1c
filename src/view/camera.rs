//! Where the view looks: a centre in metres and a zoom in pixels per metre.
//! Map y points up, screen y down.

/// The view's camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Map point at the centre of the view, metres.
    pub center: [f64; 2],
    /// Zoom, pixels per metre.
    pub px_per_m: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            center: [0.0, 0.0],
            px_per_m: 40.0,
        }
    }
}

impl Camera {
    /// Closest and farthest zoom allowed, pixels per metre.
    pub const ZOOM_RANGE: (f64, f64) = (0.05, 5000.0);

    /// Screen position (pixels from the view's top-left) of a map point, for a view of `size`.
    pub fn to_screen(&self, p: [f64; 2], size: [f64; 2]) -> [f64; 2] {
        [
            size[0] / 2.0 + (p[0] - self.center[0]) * self.px_per_m,
            size[1] / 2.0 - (p[1] - self.center[1]) * self.px_per_m,
        ]
    }

    /// The map point under a screen position.
    pub fn to_map(&self, s: [f64; 2], size: [f64; 2]) -> [f64; 2] {
        [
            self.center[0] + (s[0] - size[0] / 2.0) / self.px_per_m,
            self.center[1] - (s[1] - size[1] / 2.0) / self.px_per_m,
        ]
    }

    /// The visible map rectangle `[min, max]`.
    pub fn visible(&self, size: [f64; 2]) -> [[f64; 2]; 2] {
        let a = self.to_map([0.0, size[1]], size);
        let b = self.to_map([size[0], 0.0], size);
        [a, b]
    }

    /// Moves the view by a screen drag of `delta` pixels (content follows the mouse).
    pub fn pan(&mut self, delta: [f64; 2]) {
        self.center[0] -= delta[0] / self.px_per_m;
        self.center[1] += delta[1] / self.px_per_m;
    }

    /// Zooms by `factor` keeping the map point under `screen` fixed.
    pub fn zoom_about(&mut self, screen: [f64; 2], size: [f64; 2], factor: f64) {
        if !factor.is_finite() || factor <= 0.0 {
            return;
        }
        let before = self.to_map(screen, size);
        self.px_per_m = (self.px_per_m * factor).clamp(Self::ZOOM_RANGE.0, Self::ZOOM_RANGE.1);
        let after = self.to_map(screen, size);
        self.center[0] += before[0] - after[0];
        self.center[1] += before[1] - after[1];
    }

    /// Brings the segment `ends` into a view of `size`: nothing moves when
    /// both ends lie inside the view, a tenth of each side in from its edges;
    /// otherwise the view centres on the segment, zooming out (never in) only
    /// as far as it takes to fit the segment inside those margins. A table's
    /// "go to" shows the line it names without losing the zoom the user chose.
    pub fn reveal(&mut self, ends: [[f64; 2]; 2], size: [f64; 2]) {
        // A camera at NaN would show nothing ever after.
        if !ends.iter().flatten().all(|v| v.is_finite()) {
            return;
        }
        let inside = |p: [f64; 2]| {
            let s = self.to_screen(p, size);
            (0..2).all(|i| s[i] >= 0.1 * size[i] && s[i] <= 0.9 * size[i])
        };
        if ends.iter().all(|&p| inside(p)) {
            return;
        }
        let extent = [0, 1].map(|i| (ends[1][i] - ends[0][i]).abs());
        let fits = [0, 1]
            .map(|i| 0.8 * size[i] / extent[i])
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        self.center = [0, 1].map(|i| (ends[0][i] + ends[1][i]) / 2.0);
        self.px_per_m = self
            .px_per_m
            .min(fits)
            .clamp(Self::ZOOM_RANGE.0, Self::ZOOM_RANGE.1);
    }

    /// The view made `after` pixels wide from `before`: zooms about the
    /// centre so that it shows the same width of the map. Turning A | B on
    /// halves the view's width, and each half shows what the whole did;
    /// turning it off gives back the camera it had. A width not positive
    /// and finite (a view not yet painted) changes nothing.
    pub fn keep_width_in_view(&mut self, before: f64, after: f64) {
        let ok = |w: f64| w.is_finite() && w > 0.0;
        if !(ok(before) && ok(after)) {
            return;
        }
        let zoom = self.px_per_m * after / before;
        self.px_per_m = zoom.clamp(Self::ZOOM_RANGE.0, Self::ZOOM_RANGE.1);
    }

    /// A camera showing `bounds` whole in a view of `size`, with a margin.
    pub fn fit(bounds: [[f64; 2]; 2], size: [f64; 2]) -> Camera {
        let w = (bounds[1][0] - bounds[0][0]).max(1.0);
        let h = (bounds[1][1] - bounds[0][1]).max(1.0);
        let zoom = (size[0] / w).min(size[1] / h) * 0.9;
        Camera {
            center: [
                (bounds[0][0] + bounds[1][0]) / 2.0,
                (bounds[0][1] + bounds[1][1]) / 2.0,
            ],
            px_per_m: zoom.clamp(Self::ZOOM_RANGE.0, Self::ZOOM_RANGE.1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_view_halved_keeps_the_width_it_showed_by_hand() {
        // 800 x 400 pixels at 40 px/m about (1, 2): x from -9 to 11, y from -3 to 7.
        let mut c = Camera {
            center: [1.0, 2.0],
            px_per_m: 40.0,
        };
        assert_eq!(c.visible([800.0, 400.0]), [[-9.0, -3.0], [11.0, 7.0]]);
        // Half as wide, a little lower (a title above it): 20 px/m, the
        // same 20 m across, y from -7 to 11 now (360 px high).
        c.keep_width_in_view(800.0, 400.0);
        assert_eq!(c.px_per_m, 20.0);
        assert_eq!(c.visible([400.0, 360.0]), [[-9.0, -7.0], [11.0, 11.0]]);
        // Back to the whole: the camera it had.
        c.keep_width_in_view(400.0, 800.0);
        assert_eq!(c.px_per_m, 40.0);
        // A view never painted (egui's Rect::NOTHING is -inf wide) changes nothing.
        let mut d = c;
        d.keep_width_in_view(f32::NEG_INFINITY as f64, 400.0);
        d.keep_width_in_view(400.0, 0.0);
        assert_eq!(d, c);
    }

    #[test]
    fn screen_and_map_invert_and_y_flips() {
        let c = Camera {
            center: [1.0, 2.0],
            px_per_m: 10.0,
        };
        let size = [200.0, 100.0];
        assert_eq!(c.to_screen([1.0, 2.0], size), [100.0, 50.0]);
        // One metre up in the map is ten pixels up on screen.
        assert_eq!(c.to_screen([1.0, 3.0], size), [100.0, 40.0]);
        let m = c.to_map([37.0, 81.0], size);
        let s = c.to_screen(m, size);
        assert!((s[0] - 37.0).abs() < 1e-9 && (s[1] - 81.0).abs() < 1e-9);
    }

    #[test]
    fn zoom_keeps_the_point_under_the_mouse() {
        let mut c = Camera::default();
        let size = [400.0, 300.0];
        let mouse = [300.0, 50.0];
        let before = c.to_map(mouse, size);
        c.zoom_about(mouse, size, 2.5);
        let after = c.to_map(mouse, size);
        assert!((before[0] - after[0]).abs() < 1e-9 && (before[1] - after[1]).abs() < 1e-9);
        assert_eq!(c.px_per_m, 100.0);
    }

    #[test]
    fn reveal_moves_only_for_a_segment_out_of_view_and_zooms_only_out() {
        let size = [400.0, 200.0];
        let start = Camera {
            center: [0.0, 0.0],
            px_per_m: 10.0,
        };
        // The view spans x -20..20, y -10..10; its margins leave x -16..16, y -8..8.
        let mut c = start;
        c.reveal([[-15.0, -7.0], [15.0, 7.0]], size);
        assert_eq!(c, start);
        // One end in the margin (x 17): centred on the segment, zoom kept.
        c.reveal([[10.0, 0.0], [17.0, 2.0]], size);
        assert_eq!(c.center, [13.5, 1.0]);
        assert_eq!(c.px_per_m, 10.0);
        // A point far away (a track seen once head on): centred on it.
        c.reveal([[100.0, -50.0], [100.0, -50.0]], size);
        assert_eq!(c.center, [100.0, -50.0]);
        assert_eq!(c.px_per_m, 10.0);
        // 64 m long: 320 px (0.8 of 400) fit 64 m at 5 px/m.
        c.reveal([[0.0, 0.0], [64.0, 0.0]], size);
        assert_eq!(c.center, [32.0, 0.0]);
        assert_eq!(c.px_per_m, 5.0);
        let s = [
            c.to_screen([0.0, 0.0], size),
            c.to_screen([64.0, 0.0], size),
        ];
        assert_eq!([s[0][0], s[1][0]], [40.0, 360.0]);
        // Upright, 40 m tall: 160 px (0.8 of 200) fit 40 m at 4 px/m.
        c.reveal([[5.0, -20.0], [5.0, 20.0]], size);
        assert_eq!(c.center, [5.0, 0.0]);
        assert_eq!(c.px_per_m, 4.0);
        // Ends that are not numbers leave the camera as it was.
        let before = c;
        c.reveal([[f64::NAN, 0.0], [1e3, f64::INFINITY]], size);
        assert_eq!(c, before);
    }

    #[test]
    fn fit_shows_the_whole_box() {
        let c = Camera::fit([[0.0, 0.0], [14.0, 2.0]], [700.0, 500.0]);
        let v = c.visible([700.0, 500.0]);
        assert!(v[0][0] < 0.0 && v[1][0] > 14.0 && v[0][1] < 0.0 && v[1][1] > 2.0);
        assert!((c.px_per_m - 45.0).abs() < 1e-9); // 700 / 14 * 0.9
    }
}
