//! A minimal CDR writer for ROS 2 messages ([`CdrWriter`](crate::cdr::CdrWriter)): the
//! encapsulation header of little-endian plain CDR (`00 01 00 00`), then each primitive at an
//! offset (counted after the header) that is a multiple of its size, strings as a `uint32`
//! length counting the terminating NUL, sequences as a `uint32` count and the elements.

/// Serialises one message.
///
/// ```
/// use datamule_export::cdr::CdrWriter;
/// let mut cdr = CdrWriter::new();
/// cdr.u8(1);
/// cdr.f64(0.5); // aligned to 8 after the 4-byte header
/// assert_eq!(cdr.into_bytes().len(), 4 + 8 + 8);
/// ```
#[derive(Debug, Clone, Default)]
pub struct CdrWriter {
    bytes: Vec<u8>,
}

/// The encapsulation header: CDR_LE, no options.
const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

impl CdrWriter {
    /// An empty message (the header only).
    pub fn new() -> CdrWriter {
        CdrWriter {
            bytes: HEADER.to_vec(),
        }
    }

    /// A `uint8`.
    pub fn u8(&mut self, value: u8) {
        self.bytes.push(value);
    }

    /// An `int32`.
    pub fn i32(&mut self, value: i32) {
        self.align(4);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    /// A `uint32`.
    pub fn u32(&mut self, value: u32) {
        self.align(4);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, value: f64) {
        self.align(8);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    /// A `string`: length with the NUL, the UTF-8 bytes, the NUL.
    pub fn string(&mut self, value: &str) {
        let length = u32::try_from(value.len() + 1).unwrap_or(u32::MAX);
        self.u32(length);
        self.bytes.extend_from_slice(value.as_bytes());
        self.bytes.push(0);
    }

    /// The count of a sequence (its elements follow).
    pub fn sequence_length(&mut self, count: usize) {
        self.u32(u32::try_from(count).unwrap_or(u32::MAX));
    }

    /// The message's bytes.
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }

    fn align(&mut self, size: usize) {
        let offset = self.bytes.len() - HEADER.len();
        let padding = (size - offset % size) % size;
        self.bytes.extend(std::iter::repeat_n(0, padding));
    }
}
