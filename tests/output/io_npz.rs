//! NPZ writer: CRC-32 against published check values, and a minimal independent ZIP + NPY
//! reader that parses the written bytes back.

use rotorfault::io::{crc32, npy_bytes, npz_bytes, write_npz, NpyArray};

#[test]
fn crc32_known_vectors() {
    assert_eq!(crc32(b""), 0);
    assert_eq!(crc32(b"a"), 0xE8B7_BE43);
    assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    assert_eq!(
        crc32(b"The quick brown fox jumps over the lazy dog"),
        0x414F_A339
    );
}

fn u16le(b: &[u8], o: usize) -> usize {
    u16::from_le_bytes([b[o], b[o + 1]]) as usize
}
fn u32le(b: &[u8], o: usize) -> u32 {
    u32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]])
}

/// Parse a stored-only ZIP: (name, bytes) per member, checking signatures, sizes and CRCs
/// in both the central directory and the local headers.
fn read_zip(b: &[u8]) -> Vec<(String, Vec<u8>)> {
    let e = b.len() - 22;
    assert_eq!(u32le(b, e), 0x0605_4b50, "end record signature");
    let n = u16le(b, e + 10);
    assert_eq!(u16le(b, e + 8), n);
    let cd_size = u32le(b, e + 12) as usize;
    let cd_off = u32le(b, e + 16) as usize;
    assert_eq!(
        cd_off + cd_size,
        e,
        "central directory ends at the end record"
    );
    let mut p = cd_off;
    let mut out = Vec::new();
    for _ in 0..n {
        assert_eq!(u32le(b, p), 0x0201_4b50, "central header signature");
        assert_eq!(u16le(b, p + 10), 0, "stored");
        let crc = u32le(b, p + 16);
        let csize = u32le(b, p + 20) as usize;
        let usize_ = u32le(b, p + 24) as usize;
        assert_eq!(csize, usize_);
        let nlen = u16le(b, p + 28);
        let xlen = u16le(b, p + 30);
        let clen = u16le(b, p + 32);
        let loff = u32le(b, p + 42) as usize;
        let name = String::from_utf8(b[p + 46..p + 46 + nlen].to_vec()).unwrap();
        p += 46 + nlen + xlen + clen;
        // Local header.
        assert_eq!(u32le(b, loff), 0x0403_4b50, "local header signature");
        assert_eq!(u16le(b, loff + 8), 0);
        assert_eq!(u32le(b, loff + 14), crc);
        assert_eq!(u32le(b, loff + 18) as usize, csize);
        let lnlen = u16le(b, loff + 26);
        let lxlen = u16le(b, loff + 28);
        assert_eq!(&b[loff + 30..loff + 30 + lnlen], name.as_bytes());
        let d0 = loff + 30 + lnlen + lxlen;
        let data = b[d0..d0 + csize].to_vec();
        assert_eq!(crc32(&data), crc, "CRC of {name}");
        out.push((name, data));
    }
    assert_eq!(p, e);
    out
}

/// Parse a `.npy` v1.0 `<f8` C-order file: (shape, values).
fn read_npy(b: &[u8]) -> (Vec<usize>, Vec<f64>) {
    assert_eq!(&b[..6], b"\x93NUMPY");
    assert_eq!((b[6], b[7]), (1, 0));
    let hlen = u16le(b, 8);
    assert_eq!((10 + hlen) % 64, 0, "data aligned to 64 bytes");
    let h = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
    assert!(h.ends_with('\n'));
    assert!(h.contains("'descr': '<f8'"), "{h}");
    assert!(h.contains("'fortran_order': False"), "{h}");
    let s0 = h.find("'shape': (").unwrap() + 10;
    let s1 = s0 + h[s0..].find(')').unwrap();
    let shape: Vec<usize> = h[s0..s1]
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(|t| t.parse().unwrap())
        .collect();
    let data = &b[10 + hlen..];
    let n: usize = shape.iter().product();
    assert_eq!(data.len(), 8 * n);
    let vals = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    (shape, vals)
}

#[test]
fn npz_round_trip() {
    let a = NpyArray::vector("speed_rpm", vec![0.0, 1680.0, -2.5e-300, f64::NAN, 1e300]);
    let m = NpyArray::from_rows("orbit_m", &[vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]]).unwrap();
    let e = NpyArray::vector("empty", vec![]);
    let bytes = npz_bytes(&[a.clone(), m.clone(), e]).unwrap();
    let members = read_zip(&bytes);
    let names: Vec<&str> = members.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["speed_rpm.npy", "orbit_m.npy", "empty.npy"]);
    let (s, v) = read_npy(&members[0].1);
    assert_eq!(s, vec![5]);
    for (x, y) in v.iter().zip(&a.data) {
        assert_eq!(x.to_bits(), y.to_bits());
    }
    let (s, v) = read_npy(&members[1].1);
    assert_eq!(s, vec![2, 3]);
    assert_eq!(v, m.data);
    let (s, v) = read_npy(&members[2].1);
    assert_eq!(s, vec![0]);
    assert!(v.is_empty());
    // The member bytes are exactly the .npy encoding.
    assert_eq!(members[0].1, npy_bytes(&a).unwrap());
    // For a manual check with Python's zipfile / NumPy: keep a copy.
    if let Some(p) = std::env::var_os("ROTORFAULT_NPZ_CHECK") {
        std::fs::write(p, &bytes).unwrap();
    }
}

#[test]
fn npz_writes_file_and_rejects_bad_input() {
    let dir = std::env::temp_dir().join(format!("rotorfault-io-npz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("data.npz");
    write_npz(&path, &[NpyArray::vector("x", vec![1.0, 2.0])]).unwrap();
    let b = std::fs::read(&path).unwrap();
    assert_eq!(read_zip(&b).len(), 1);
    // Deterministic output.
    assert_eq!(
        b,
        npz_bytes(&[NpyArray::vector("x", vec![1.0, 2.0])]).unwrap()
    );
    // Shape mismatch, duplicate and bad names.
    assert!(npz_bytes(&[NpyArray::matrix("m", 2, 2, vec![1.0])]).is_err());
    assert!(npz_bytes(&[NpyArray::vector("x", vec![]), NpyArray::vector("x", vec![])]).is_err());
    assert!(npz_bytes(&[NpyArray::vector("a/b", vec![])]).is_err());
    assert!(NpyArray::from_rows("r", &[vec![1.0], vec![1.0, 2.0]]).is_err());
    let err = write_npz(&dir.join("bad.npz"), &[NpyArray::vector("", vec![])]).unwrap_err();
    assert!(
        err.is_input() && err.to_string().contains("bad.npz"),
        "{err}"
    );
    assert!(!dir.join("bad.npz").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
