//! NumPy `.npz` writer, self-contained (no zip crate).
//!
//! An `.npz` file is a ZIP archive whose members are `.npy` files named `<array>.npy`;
//! `numpy.load("x.npz")["amplitude_um"]` gives the array back. This writer produces
//! * `.npy` format version 1.0: magic `\x93NUMPY`, version `1 0`, a little-endian `u16`
//!   header length, an ASCII Python-dict header
//!   `{'descr': '<f8', 'fortran_order': False, 'shape': (r, c), }` padded with blanks and a
//!   final `\n` so that the data start on a 64-byte boundary, then the `f64` values,
//!   little-endian, C (row-major) order;
//! * a ZIP archive (PKWARE APPNOTE 6.3): "stored" members (method 0, no compression), each
//!   with a local file header, its CRC-32 and sizes, then a central directory and the
//!   end-of-central-directory record. No ZIP64: each member and the whole archive must stay
//!   below 4 GiB. Timestamps are fixed at 1980-01-01 00:00 (the DOS epoch) so that equal
//!   data give byte-identical files.

use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use std::path::Path;

/// One named array of `f64`, 1-D or 2-D (any rank ≥ 0 is accepted), C order.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyArray {
    /// Member name without `.npy`; put the unit in it (`speed_rpm`, `orbit_y_m`).
    pub name: String,
    pub shape: Vec<usize>,
    /// Values in C (row-major) order; `data.len()` equals the product of `shape`.
    pub data: Vec<f64>,
}

impl NpyArray {
    /// A 1-D array.
    pub fn vector(name: impl Into<String>, data: Vec<f64>) -> Self {
        NpyArray {
            name: name.into(),
            shape: vec![data.len()],
            data,
        }
    }
    /// A 2-D array of `rows × cols` from row-major `data`.
    pub fn matrix(name: impl Into<String>, rows: usize, cols: usize, data: Vec<f64>) -> Self {
        NpyArray {
            name: name.into(),
            shape: vec![rows, cols],
            data,
        }
    }
    /// A 2-D array from rows of equal length.
    pub fn from_rows(name: impl Into<String>, rows: &[Vec<f64>]) -> Result<Self> {
        let name = name.into();
        let cols = rows.first().map_or(0, |r| r.len());
        if let Some((i, r)) = rows.iter().enumerate().find(|(_, r)| r.len() != cols) {
            return Err(Error::input(format!(
                "array `{name}`: row {i} has {} values, row 0 has {cols}",
                r.len()
            )));
        }
        Ok(NpyArray {
            name,
            shape: vec![rows.len(), cols],
            data: rows.iter().flatten().copied().collect(),
        })
    }
}

/// CRC-32 (ISO-HDLC / IEEE 802.3, as used by ZIP and PNG): reflected polynomial
/// `0xEDB88320`, initial value and final XOR `0xFFFFFFFF`. `crc32(b"123456789") == 0xCBF43926`.
pub fn crc32(bytes: &[u8]) -> u32 {
    static TABLE: std::sync::OnceLock<[u32; 256]> = std::sync::OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let mut t = [0u32; 256];
        for (i, e) in t.iter_mut().enumerate() {
            let mut c = i as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
            *e = c;
        }
        t
    });
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c = table[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8);
    }
    c ^ 0xFFFF_FFFF
}

/// The `.npy` (format 1.0) bytes of one array.
pub fn npy_bytes(a: &NpyArray) -> Result<Vec<u8>> {
    let n: usize = a.shape.iter().product();
    if n != a.data.len() {
        return Err(Error::input(format!(
            "array `{}`: shape {:?} needs {n} values, got {}",
            a.name,
            a.shape,
            a.data.len()
        )));
    }
    let shape = match a.shape.len() {
        0 => "()".to_string(),
        1 => format!("({},)", a.shape[0]),
        _ => format!(
            "({})",
            a.shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape}, }}");
    // magic (6) + version (2) + header length (2) + header, ending in '\n', multiple of 64.
    let unpadded = 10 + header.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    header.extend(std::iter::repeat_n(' ', pad));
    header.push('\n');
    let hlen = u16::try_from(header.len())
        .map_err(|_| Error::input(format!("array `{}`: .npy header too long", a.name)))?;
    let mut out = Vec::with_capacity(10 + header.len() + 8 * n);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&hlen.to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for v in &a.data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    Ok(out)
}

const DOS_TIME: u16 = 0; // 00:00:00
const DOS_DATE: u16 = (1 << 5) | 1; // 1980-01-01

fn u32_size(n: usize, what: &str) -> Result<u32> {
    u32::try_from(n).map_err(|_| Error::input(format!("{what} exceeds 4 GiB (no ZIP64 support)")))
}

/// The bytes of an `.npz` archive holding `arrays` in the order given.
pub fn npz_bytes(arrays: &[NpyArray]) -> Result<Vec<u8>> {
    for (i, a) in arrays.iter().enumerate() {
        if a.name.is_empty()
            || a.name.contains(['/', '\\'])
            || a.name.chars().any(|c| c.is_control())
        {
            return Err(Error::input(format!(
                "array name `{}` is not a plain file name",
                a.name
            )));
        }
        if arrays[..i].iter().any(|o| o.name == a.name) {
            return Err(Error::input(format!(
                "array name `{}` appears twice",
                a.name
            )));
        }
    }
    let n_entries = u16::try_from(arrays.len())
        .map_err(|_| Error::input("more than 65535 arrays in one .npz"))?;
    let mut out = Vec::new();
    let mut central = Vec::new();
    for a in arrays {
        let data = npy_bytes(a)?;
        let name = format!("{}.npy", a.name);
        let name_len = u16::try_from(name.len())
            .map_err(|_| Error::input(format!("array name `{}` too long", a.name)))?;
        let crc = crc32(&data);
        let size = u32_size(data.len(), &format!("array `{}`", a.name))?;
        let offset = u32_size(out.len(), "the .npz archive")?;
        // Local file header.
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        out.extend_from_slice(&20u16.to_le_bytes()); // version needed: 2.0
        out.extend_from_slice(&0u16.to_le_bytes()); // flags
        out.extend_from_slice(&0u16.to_le_bytes()); // method: stored
        out.extend_from_slice(&DOS_TIME.to_le_bytes());
        out.extend_from_slice(&DOS_DATE.to_le_bytes());
        out.extend_from_slice(&crc.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes()); // compressed size
        out.extend_from_slice(&size.to_le_bytes()); // uncompressed size
        out.extend_from_slice(&name_len.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes()); // extra length
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(&data);
        // Central directory entry.
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        central.extend_from_slice(&((3u16 << 8) | 20).to_le_bytes()); // made by: Unix, 2.0
        central.extend_from_slice(&20u16.to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes());
        central.extend_from_slice(&DOS_TIME.to_le_bytes());
        central.extend_from_slice(&DOS_DATE.to_le_bytes());
        central.extend_from_slice(&crc.to_le_bytes());
        central.extend_from_slice(&size.to_le_bytes());
        central.extend_from_slice(&size.to_le_bytes());
        central.extend_from_slice(&name_len.to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes()); // extra length
        central.extend_from_slice(&0u16.to_le_bytes()); // comment length
        central.extend_from_slice(&0u16.to_le_bytes()); // disk number start
        central.extend_from_slice(&0u16.to_le_bytes()); // internal attributes
        central.extend_from_slice(&((0o100644u32) << 16).to_le_bytes()); // rw-r--r-- file
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(name.as_bytes());
    }
    let cd_offset = u32_size(out.len(), "the .npz archive")?;
    let cd_size = u32_size(central.len(), "the .npz central directory")?;
    out.extend_from_slice(&central);
    u32_size(out.len(), "the .npz archive")?;
    // End of central directory record.
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes()); // this disk
    out.extend_from_slice(&0u16.to_le_bytes()); // disk with the central directory
    out.extend_from_slice(&n_entries.to_le_bytes());
    out.extend_from_slice(&n_entries.to_le_bytes());
    out.extend_from_slice(&cd_size.to_le_bytes());
    out.extend_from_slice(&cd_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes()); // comment length
    Ok(out)
}

/// Write `arrays` to an `.npz` file at `path`, atomically.
pub fn write_npz(path: &Path, arrays: &[NpyArray]) -> Result<()> {
    let bytes = npz_bytes(arrays).map_err(|e| match e {
        Error::Input(m) => Error::input(format!("{}: {m}", path.display())),
        other => other,
    })?;
    write_atomic(path, &bytes)
}
