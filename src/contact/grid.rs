//! Uniform-grid broad phase (NBS-style): O(N) in the number of candidate triangles.

/// Reusable buffers of the broad phase.
#[derive(Default, Debug, Clone)]
pub struct ContactGrid {
    cell_start: Vec<u32>,
    cell_items: Vec<u32>,
    cell_of: Vec<u32>,
    boxes: Vec<[f64; 4]>,
    fill: Vec<u32>,
}

impl ContactGrid {
    /// Finds all pairs `(a, b)`, `a < b`, of candidate triangles whose boxes, grown by
    /// `buffer`, overlap and for which `accept(a, b)` holds. `pairs` is cleared and
    /// left sorted. Triangles are binned by box centre into cells no smaller than the
    /// largest grown box, so only the 3×3 neighbouring cells need checking.
    pub fn detect(
        &mut self,
        candidates: &[u32],
        tri_box: impl Fn(u32) -> [f64; 4],
        buffer: f64,
        accept: impl Fn(u32, u32) -> bool,
        pairs: &mut Vec<[u32; 2]>,
    ) {
        pairs.clear();
        let n = candidates.len();
        if n < 2 {
            return;
        }
        self.boxes.clear();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let mut size: f64 = 0.0;
        for &t in candidates {
            let mut b = tri_box(t);
            b[0] -= 0.5 * buffer;
            b[1] -= 0.5 * buffer;
            b[2] += 0.5 * buffer;
            b[3] += 0.5 * buffer;
            size = size.max(b[2] - b[0]).max(b[3] - b[1]);
            lo = [lo[0].min(b[0]), lo[1].min(b[1])];
            hi = [hi[0].max(b[2]), hi[1].max(b[3])];
            self.boxes.push(b);
        }
        let mut cell = size.max(1e-12);
        let extent = [(hi[0] - lo[0]).max(cell), (hi[1] - lo[1]).max(cell)];
        // keep the grid no larger than about 4 cells per triangle
        while (extent[0] / cell).ceil() * (extent[1] / cell).ceil() > 4.0 * n as f64 + 16.0 {
            cell *= 1.5;
        }
        let nx = (extent[0] / cell).ceil() as usize + 1;
        let ny = (extent[1] / cell).ceil() as usize + 1;
        let cell_index = |b: &[f64; 4]| {
            let cx = ((0.5 * (b[0] + b[2]) - lo[0]) / cell) as usize;
            let cy = ((0.5 * (b[1] + b[3]) - lo[1]) / cell) as usize;
            (cx.min(nx - 1), cy.min(ny - 1))
        };
        self.cell_start.clear();
        self.cell_start.resize(nx * ny + 1, 0);
        self.cell_of.clear();
        for b in &self.boxes {
            let (cx, cy) = cell_index(b);
            let c = cy * nx + cx;
            self.cell_of.push(c as u32);
            self.cell_start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_items.clear();
        self.cell_items.resize(n, 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.cell_start);
        for (i, &c) in self.cell_of.iter().enumerate() {
            self.cell_items[self.fill[c as usize] as usize] = i as u32;
            self.fill[c as usize] += 1;
        }
        for i in 0..n {
            let c = self.cell_of[i] as usize;
            let (cx, cy) = (c % nx, c / nx);
            let bi = self.boxes[i];
            for gy in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                for gx in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
                    let g = gy * nx + gx;
                    for &j in &self.cell_items
                        [self.cell_start[g] as usize..self.cell_start[g + 1] as usize]
                    {
                        let j = j as usize;
                        if j <= i {
                            continue;
                        }
                        let bj = self.boxes[j];
                        if bi[0] > bj[2] || bj[0] > bi[2] || bi[1] > bj[3] || bj[1] > bi[3] {
                            continue;
                        }
                        let (a, b) = (candidates[i], candidates[j]);
                        let (a, b) = if a < b { (a, b) } else { (b, a) };
                        if accept(a, b) {
                            pairs.push([a, b]);
                        }
                    }
                }
            }
        }
        pairs.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_same_pairs_as_brute_force() {
        let mut rnd = crate::testing::uniform01(12345);
        let boxes: Vec<[f64; 4]> = (0..400)
            .map(|_| {
                let (x, y, s) = (rnd() * 10.0, rnd() * 10.0, 0.05 + rnd() * 0.3);
                [x, y, x + s, y + s]
            })
            .collect();
        let cand: Vec<u32> = (0..400).collect();
        let mut pairs = Vec::new();
        ContactGrid::default().detect(&cand, |t| boxes[t as usize], 0.01, |_, _| true, &mut pairs);
        let mut brute = Vec::new();
        for i in 0..400 {
            for j in i + 1..400 {
                let (a, b) = (boxes[i], boxes[j]);
                let h = 0.005;
                if !(a[0] - h > b[2] + h
                    || b[0] - h > a[2] + h
                    || a[1] - h > b[3] + h
                    || b[1] - h > a[3] + h)
                {
                    brute.push([i as u32, j as u32]);
                }
            }
        }
        assert_eq!(pairs, brute);
    }
}
