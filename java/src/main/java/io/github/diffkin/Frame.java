package io.github.diffkin;

/**
 * The frame of a geometric Jacobian: reference point and coordinates of the twist
 * (spec/CONVENTIONS.md, section 4, and its table of which peer call each one reproduces).
 */
public enum Frame implements Names.Named {
    /** {@code Js}, {@code [V_s] = Tdot T^-1}: world coordinates, reference point at the world origin. */
    SPACE("space"),
    /** {@code Jb}, {@code [V_b] = T^-1 Tdot}: end-effector coordinates and origin. */
    BODY("body"),
    /** {@code Jh}: world coordinates, reference point at the end-effector origin ({@code pdot}). */
    HYBRID("hybrid");

    private final String id;

    Frame(String id) {
        this.id = id;
    }

    /** @return the name used in files and in the other languages */
    @Override
    public String id() {
        return id;
    }

    /**
     * @param id {@code "space"}, {@code "body"} or {@code "hybrid"}
     * @return the frame of that name
     * @throws DiffkinException {@code unknown_frame} for any other name
     */
    public static Frame of(String id) {
        return Names.choice(values(), id, "unknown_frame", "frame");
    }
}
