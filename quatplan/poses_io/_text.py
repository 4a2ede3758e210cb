"""A pose file's text: its bytes (within the size limit), their encoding, its lines and the cells
of a line."""

from __future__ import annotations

import codecs
import contextlib
import csv
import os
import re

from ._refusals import MAX_FILE_BYTES, MAX_LINE_CHARS, PosesError

# Control characters that do not belong in a text file (tab, LF and CR do).
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x0c\x0e-\x1f\x7f-\x9f\u2028\u2029]")


def _read_bytes(path, source):
    try:
        with open(path, "rb", buffering=0) as f:
            size = os.fstat(f.fileno()).st_size
            if size > MAX_FILE_BYTES:
                raise PosesError(
                    source,
                    None,
                    f"the file has {size:,} bytes, more than the "
                    f"limit of {MAX_FILE_BYTES:,}; not read",
                )
            # A regular file is read in one call of exactly its size (no over-allocation),
            # then in chunks if it grew or reports no size (pipes, devices): never the whole
            # limit at once, and never more than MAX_FILE_BYTES + 1 bytes.
            chunks, total = [], 0
            if size > 0:
                chunks.append(f.read(size))
                total = len(chunks[0])
            while total <= MAX_FILE_BYTES:
                chunk = f.read(
                    1 if size > 0 and total == size else min(1 << 20, MAX_FILE_BYTES + 1 - total)
                )
                if not chunk:
                    break
                chunks.append(chunk)
                total += len(chunk)
            data = chunks[0] if len(chunks) == 1 else b"".join(chunks)
    except OSError as exc:
        raise PosesError(source, None, f"cannot read: {exc.strerror or exc}") from None
    except ValueError as exc:  # e.g. a NUL character in the path
        raise PosesError(source, None, f"cannot read: {exc}") from None
    if len(data) > MAX_FILE_BYTES:
        raise PosesError(
            source, None, f"the file has more than {MAX_FILE_BYTES:,} bytes, the limit; not read"
        )
    return data


def _lines(text):
    """(line number, text or None if longer than MAX_LINE_CHARS, length) of each line.

    Lines end at LF, CR LF or CR, as in the file; no copy of the whole text is made when it
    has no CR.
    """
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    start, end_all, lineno = 0, len(text), 0
    while start < end_all:
        end = text.find("\n", start)
        if end < 0:
            end = end_all
        lineno += 1
        length = end - start
        yield lineno, (text[start:end] if length <= MAX_LINE_CHARS else None), length
        start = end + 1


def _line_of(text, pos):
    """The 1-based line of character ``pos`` (lines end at LF, CR LF or CR)."""
    head = text[:pos]
    return head.count("\n") + head.count("\r") - head.count("\r\n") + 1


#: Bytes of latin-1 and cp1252 alike that robot exports have in headers and comments: the
#: degree sign, micro, squared, cubed, plus-minus, middle dot, and the German and French
#: letters of both encodings' common part (the same bytes in cp1250 too).
_WESTERN = frozenset(
    "\u00b0\u00b5\u00b2\u00b3\u00b1\u00b7\u00e4\u00f6\u00fc\u00c4\u00d6\u00dc"
    "\u00df\u00e9\u00e8\u00e0\u00e7".encode("latin-1")
)


def _with_bom(data, source):
    """(text, encoding name) of data that starts with a UTF-8, UTF-16 or UTF-32 byte-order
    mark, or (None, None); data invalid in the encoding its mark names is refused."""
    boms = (
        (codecs.BOM_UTF8, "utf-8-sig", "UTF-8"),
        (codecs.BOM_UTF32_LE, "utf-32", "UTF-32"),
        (codecs.BOM_UTF32_BE, "utf-32", "UTF-32"),
        (codecs.BOM_UTF16_LE, "utf-16", "UTF-16"),
        (codecs.BOM_UTF16_BE, "utf-16", "UTF-16"),
    )
    for bom, codec, label in boms:
        if data.startswith(bom):
            body = data[len(bom) :]
            try:
                return (
                    body.decode(
                        codec.replace("-sig", "")
                        + (
                            ""
                            if label == "UTF-8"
                            else ("-le" if bom.startswith(b"\xff") else "-be")
                        )
                    ),
                    codec,
                )
            except UnicodeDecodeError as exc:
                good = body[: exc.start].decode(exc.encoding)
                raise PosesError(
                    source,
                    _line_of(good, len(good)),
                    f"starts with a {label} byte-order mark but is not valid "
                    f"{label} (byte {exc.start + len(bom)}: {exc.reason}); save "
                    "it as UTF-8",
                ) from None
    return None, None


def _decode(data, source):
    """(text, encoding name): UTF-8 (BOM optional), UTF-16/32 with a BOM, else detected."""
    text, encoding = _with_bom(data, source)
    if text is None and b"\x00" not in data:
        with contextlib.suppress(UnicodeDecodeError):  # not UTF-8: detect the encoding below
            text, encoding = data.decode("utf-8"), "utf-8"
    if text is None and b"\x00" not in data and set(data) - set(range(128)) <= _WESTERN:
        # a few degree signs or umlauts in a header or comment are too little text for
        # detection (A\xb0 was read as mac_latin2, "A\u012f"): these bytes are the same
        # characters in latin-1 and cp1252, the encodings of Western European Windows exports
        text, encoding = data.decode("cp1252"), "cp1252"
    if text is None:
        try:
            from charset_normalizer import from_bytes

            best = from_bytes(data).best()
            if best is not None:
                text, encoding = str(best), best.encoding
        except Exception:  # noqa: BLE001 - detection failing is "cannot tell"
            best = None
        if text is None:
            raise PosesError(
                source,
                None,
                "cannot tell the text encoding: it is not UTF-8 and "
                "no other encoding fits (is it a text file?); save "
                "it as UTF-8",
            )
    bad = _CONTROL.search(text)
    if bad:
        raise PosesError(
            source,
            _line_of(text, bad.start()),
            f"control character U+{ord(bad.group()):04X} (read as {encoding}); "
            "this is not a text file of poses",
        )
    return text, encoding


def _cells(line_text, source, lineno):
    """Split one line into cells: commas, with optional double quotes (csv rules; spaces
    around a quoted cell are allowed). A quote left open is refused: cells cannot span lines."""
    if '"' not in line_text:
        return line_text.split(",")
    if line_text.count('"') % 2:
        raise PosesError(
            source,
            lineno,
            "a double quote is not closed on this line; quoted cells must close on their line",
        )
    rows = list(csv.reader([line_text], strict=False, skipinitialspace=True))
    return rows[0] if rows else [""]
