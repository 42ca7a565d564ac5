//! Binning: each setup task fills a [`Chunk`] with its primitives and, per tile, the list of
//! those that touch it. Tiles walk the chunks in order, so the primitives of a tile are seen
//! in draw order without a global merge.

use crate::abi::Plane;
use crate::draw::DrawStats;
use crate::limits::{TILE_ORDER, TILE_SIZE};
use crate::setup::{Coverage, Prim};

/// The primitives of one contiguous range of a draw, binned.
#[derive(Default)]
pub(crate) struct Chunk {
    pub prims: Vec<Prim>,
    /// Input planes of all primitives, `n_inputs` per primitive from `Prim::planes`.
    pub planes: Vec<Plane>,
    /// `(tile, primitive)` pairs in primitive order, before [`Chunk::finish`].
    pairs: Vec<(u32, u32)>,
    /// Per tile `t`: its primitives are `bin_prims[bin_offsets[t]..bin_offsets[t + 1]]`.
    bin_offsets: Vec<u32>,
    bin_prims: Vec<u32>,
    pub stats: DrawStats,
}

impl Chunk {
    /// Empties the chunk for another draw, keeping its allocations.
    pub fn clear(&mut self) {
        self.prims.clear();
        self.planes.clear();
        self.pairs.clear();
        self.bin_offsets.clear();
        self.bin_prims.clear();
        self.stats = DrawStats::default();
    }

    /// Adds a primitive and bins it into the tiles of its bounding box that it may touch.
    pub fn push(&mut self, prim: Prim, tiles_x: u32) {
        let id = self.prims.len() as u32;
        let b = prim.bbox;
        let (tx0, ty0) = (b.x0 >> TILE_ORDER, b.y0 >> TILE_ORDER);
        let (tx1, ty1) = ((b.x1 - 1) >> TILE_ORDER, (b.y1 - 1) >> TILE_ORDER);
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                // Only large triangles are tested against each tile; in one tile, the box
                // already says it all.
                let one_tile = tx0 == tx1 && ty0 == ty1;
                if let (Coverage::Triangle(edges), false) = (&prim.coverage, one_tile) {
                    let (x, y) = (i64::from(tx * TILE_SIZE), i64::from(ty * TILE_SIZE));
                    let last = i64::from(TILE_SIZE - 1);
                    let outside = edges
                        .iter()
                        .any(|e| e.at(x, y) + e.a.max(0) * last + e.b.max(0) * last < 0);
                    if outside {
                        continue;
                    }
                }
                self.pairs.push((ty as u32 * tiles_x + tx as u32, id));
            }
        }
        self.stats.primitives_rasterized += 1;
        self.prims.push(prim);
    }

    /// Sorts the pairs into per-tile lists (a stable counting sort keeps primitive order).
    pub fn finish(&mut self, n_tiles: usize) {
        let offsets = &mut self.bin_offsets;
        offsets.clear();
        offsets.resize(n_tiles + 1, 0);
        for &(t, _) in &self.pairs {
            offsets[t as usize + 1] += 1;
        }
        for t in 0..n_tiles {
            offsets[t + 1] += offsets[t];
        }
        let mut fill = offsets.clone();
        self.bin_prims.clear();
        self.bin_prims.resize(self.pairs.len(), 0);
        for &(t, p) in &self.pairs {
            self.bin_prims[fill[t as usize] as usize] = p;
            fill[t as usize] += 1;
        }
        self.pairs.clear();
    }

    /// The primitives binned to `tile`, in order.
    #[inline]
    pub fn bin(&self, tile: usize) -> &[u32] {
        match (self.bin_offsets.get(tile), self.bin_offsets.get(tile + 1)) {
            (Some(&a), Some(&b)) => &self.bin_prims[a as usize..b as usize],
            _ => &[],
        }
    }
}
