"""Read the journal of an unfinished sweep (`OUT.h5.journal`, docs/hdf5-layout.md, "The
journal"): which runs it holds, and where it is damaged. Independent of the tool (it
reads the documented format with zlib's CRC-32), so tests check the two against each
other.

    python scripts/journal.py results/big.h5.journal     # one line per finished run
"""
import struct
import sys
import zlib

MAGIC = b"tissuegrowth-jnl"
FORMAT_VERSION = 1
FILE_HEADER_LEN = 24
RECORD_MAGIC = b"TGRN"
RECORD_HEADER_LEN = 20


def records(path):
    """(id, header offset, record length, ok) of every record whose header checks out, in
    file order, and the byte where the whole records end (a torn tail after it)."""
    data = open(path, "rb").read()
    if len(data) < FILE_HEADER_LEN:
        return [], 0
    if data[:16] != MAGIC or struct.unpack_from("<I", data, 16)[0] != FORMAT_VERSION:
        raise ValueError(f"{path}: not a journal of format {FORMAT_VERSION}")
    out, pos = [], FILE_HEADER_LEN
    while pos + RECORD_HEADER_LEN <= len(data):
        head = data[pos:pos + RECORD_HEADER_LEN]
        length, crc, own = struct.unpack_from("<QII", head, 4)
        if head[:4] != RECORD_MAGIC or zlib.crc32(head[:16]) != own:
            break
        start = pos + RECORD_HEADER_LEN
        if start + length > len(data):
            break
        payload = data[start:start + length]
        (n,) = struct.unpack_from("<Q", payload, 0)
        run_id = payload[8:8 + n].decode()
        out.append((run_id, pos, RECORD_HEADER_LEN + length, zlib.crc32(payload) == crc))
        pos = start + length
    return out, pos


def finished(path):
    """Ids of the runs the journal holds whole (what a resume reuses)."""
    recs, _ = records(path)
    return [r[0] for r in recs if r[3]]


if __name__ == "__main__":
    recs, end = records(sys.argv[1])
    for run_id, at, length, ok in recs:
        print(f"{run_id}  byte {at}  {length} bytes  {'ok' if ok else 'CHECKSUM FAILS'}")
    size = len(open(sys.argv[1], "rb").read())
    if end < size:
        print(f"torn tail: {size - end} bytes after byte {end} (ignored on resume)")
