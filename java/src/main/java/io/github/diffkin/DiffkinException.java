package io.github.diffkin;

/**
 * The one exception that diffkin throws for invalid input: a model, a model file, a URDF, a
 * {@code q}, or an output buffer that does not pass validation.
 *
 * <p>{@link #code()} is one of the stable codes of spec/CONVENTIONS.md, section 9
 * ({@code "json_syntax"}, {@code "bad_screw_axis"}, {@code "q_shape"}, ...). The message
 * names where the error happened (file or source, field path such as
 * {@code dh.joints[2].alpha}, joint index), what was expected and what came.
 *
 * <p>An output array of the wrong length and a workspace too small for the robot throw it
 * with {@code wrong_shape}, as in C++.
 */
public final class DiffkinException extends RuntimeException {
    private static final long serialVersionUID = 1L;

    private final String code;

    /**
     * @param code    a code of CONVENTIONS.md section 9
     * @param message where, what was expected, what came
     */
    public DiffkinException(String code, String message) {
        super(message);
        this.code = code;
    }

    /** @return the stable error code, for example {@code "not_rigid"} */
    public String code() {
        return code;
    }

    @Override
    public String toString() {
        return "DiffkinException[" + code + "]: " + getMessage();
    }
}
