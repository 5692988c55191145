package io.github.diffkin;

/** Names of enum constants in files and messages. */
final class Names {
    /** A constant with the lower-case name used in files and in the other languages. */
    interface Named {
        String id();
    }

    private Names() {}

    /**
     * @return {@code s} in double quotes, or {@code null}, with double quotes, backslashes,
     *         control and non-ASCII characters escaped as in JSON (spec/CONVENTIONS.md, section 8.1)
     */
    static String quote(String s) {
        return s == null ? "null" : "\"" + ascii(s).replace("\"", "\\\"") + "\"";
    }

    /**
     * @return {@code s} with backslashes doubled and control and non-ASCII characters written
     *         as JSON's four-hex-digit escapes (a lone surrogate included), so that a message
     *         never carries raw bytes
     */
    static String ascii(String s) {
        StringBuilder out = null;
        for (int i = 0; i < s.length(); i++) {
            char c = s.charAt(i);
            boolean plain = c >= 0x20 && c < 0x7f && c != '\\';
            if (out == null && !plain) {
                out = new StringBuilder(s.length() + 16).append(s, 0, i);
            }
            if (out != null) {
                if (plain) {
                    out.append(c);
                } else if (c == '\\') {
                    out.append("\\\\");
                } else {
                    out.append(String.format("\\u%04x", (int) c));
                }
            }
        }
        return out == null ? s : out.toString();
    }

    /** @return {@code "source: "}, or nothing when there is no source */
    static String prefix(String source) {
        return source == null || source.isEmpty() ? "" : source + ": ";
    }

    /**
     * @param where a name or a {@link Where}, spelt out only in the message
     * @return the constant named {@code id}
     * @throws DiffkinException {@code code}, naming {@code where}, the names expected and {@code id}
     */
    static <E extends Named> E choice(E[] values, String id, String code, Object where) {
        StringBuilder expected = new StringBuilder();
        for (int i = 0; i < values.length; i++) {
            if (values[i].id().equals(id)) {
                return values[i];
            }
            expected.append(i == 0 ? "" : i == values.length - 1 ? " or " : ", ")
                    .append(quote(values[i].id()));
        }
        throw new DiffkinException(code, where + ": expected " + expected + ", got " + quote(id));
    }
}
