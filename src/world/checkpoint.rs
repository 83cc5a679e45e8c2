//! Checkpoint and restart: the whole world — particles, shapes, materials, contacts with their
//! warm starts and spring histories, walls with their motion and servo state, effects, the
//! neighbour list, time — in one file, so that a resumed run is bit-identical to one that never
//! stopped (the forces of the saved state travel with it: nothing is re-evaluated on load).
//!
//! File layout: `MAGIC` (8 bytes), format version (u32 LE), payload length (u64 LE), CRC-32 of
//! the payload (u32 LE), payload (postcard-encoded `World`; f64 as their IEEE bits). A truncated
//! or altered file fails the length or CRC check before anything is decoded; saving writes a
//! temporary file next to the target and renames it, so a failed save leaves an old checkpoint.

use super::format::{decoding_as, encoding_as, unsupported, CHECKPOINT_VERSION};
use super::world::World;
use crate::error::{DemError, DemResult};
use std::path::Path;

const MAGIC: &[u8; 8] = b"DEMSHCK\x01";
const HEADER: usize = 8 + 4 + 8 + 4;

fn err(path: &Path, reason: impl Into<String>) -> DemError {
    DemError::Checkpoint {
        path: path.display().to_string(),
        reason: reason.into(),
    }
}

impl World {
    /// The checkpoint as bytes (see the module docs for the layout).
    pub fn checkpoint_bytes(&self) -> DemResult<Vec<u8>> {
        self.checkpoint_bytes_as(CHECKPOINT_VERSION)
    }

    /// The checkpoint in format `version` (`OLDEST_READABLE` up to the current one), for a
    /// build that reads only an older format (an A/B of two builds on one saved bed). Version
    /// 2 leaves out the SQ warm starts' last moves: loaded, the next step predicts their
    /// starts as on a contact's first persisting step, so it is not bit-identical to a run
    /// resumed from the current format.
    pub fn checkpoint_bytes_as(&self, version: u32) -> DemResult<Vec<u8>> {
        let mem = Path::new("<memory>");
        if let Some(why) = unsupported(version, "writes") {
            return Err(err(mem, why));
        }
        let payload = encoding_as(version, || postcard::to_stdvec(self))
            .map_err(|e| err(mem, e.to_string()))?;
        let mut out = Vec::with_capacity(HEADER + payload.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&version.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        out.extend_from_slice(&payload);
        Ok(out)
    }

    /// A world from checkpoint bytes; `path` only names the source in errors.
    pub fn from_checkpoint_bytes(bytes: &[u8], path: &Path) -> DemResult<World> {
        if bytes.len() < HEADER || &bytes[..8] != MAGIC {
            return Err(err(path, "not a dem_shapes checkpoint (bad header)"));
        }
        let u32_at =
            |k: usize| u32::from_le_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
        let version = u32_at(8);
        if let Some(why) = unsupported(version, "reads") {
            return Err(err(path, why));
        }
        let len = u64::from(u32_at(12)) | (u64::from(u32_at(16)) << 32);
        let crc = u32_at(20);
        let payload = &bytes[HEADER..];
        if payload.len() as u64 != len {
            return Err(err(
                path,
                format!(
                    "truncated or padded: payload of {} bytes, header says {len}",
                    payload.len()
                ),
            ));
        }
        if crc32fast::hash(payload) != crc {
            return Err(err(path, "corrupt: checksum mismatch"));
        }
        decoding_as(version, || postcard::from_bytes(payload))
            .map_err(|e| err(path, format!("undecodable: {e}")))
    }

    /// Write the checkpoint to `path` (atomically: a temporary file, then a rename).
    pub fn save_checkpoint(&self, path: &Path) -> DemResult<()> {
        let bytes = self.checkpoint_bytes()?;
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        let tmp = std::path::PathBuf::from(tmp);
        std::fs::write(&tmp, &bytes).map_err(|e| err(path, e.to_string()))?;
        std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            err(path, e.to_string())
        })
    }

    /// Read a world from the checkpoint at `path`.
    pub fn load_checkpoint(path: &Path) -> DemResult<World> {
        let bytes = std::fs::read(path).map_err(|e| err(path, e.to_string()))?;
        World::from_checkpoint_bytes(&bytes, path)
    }
}
