package io.github.diffkin;

/**
 * Joint type, as classified from its screw (spec/CONVENTIONS.md, section 5). DH joints are
 * {@link #REVOLUTE} or {@link #PRISMATIC}; a PoE screw with nonzero pitch is a {@link #SCREW}.
 */
public enum JointType implements Names.Named {
    /** {@code S = (w, -w x r)}, {@code |w| = 1}, pitch 0; {@code q} in radians. */
    REVOLUTE("revolute"),
    /** {@code S = (0, v)}, {@code |v| = 1}; {@code q} in metres. */
    PRISMATIC("prismatic"),
    /** Helical, {@code S = (w, -w x r + h w)}, {@code |w| = 1}, pitch {@code h != 0}; {@code q} in radians. */
    SCREW("screw");

    private final String id;

    JointType(String id) {
        this.id = id;
    }

    /** @return the lower-case name, as in model files */
    @Override
    public String id() {
        return id;
    }
}
