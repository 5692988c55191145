package io.github.diffkin;

import java.util.Arrays;

/**
 * A named frame of a URDF robot (spec/CONVENTIONS.md, section 6.7): a link of the file that
 * hangs from a chain link (or the base link) through fixed joints only. Its pose is
 * {@code frames(q)[link] · T_link_frame}, {@code T_link_frame} the product of the fixed
 * joints' origins from that link down to it.
 *
 * @param name         the URDF link's name
 * @param link         the chain link it hangs from, an index into {@link Robot#linkNames()}
 * @param T_link_frame row-major 4x4 {@code double[16]}, rigid; copied in and out
 */
public record NamedFrame(String name, int link, double[] T_link_frame) {
    /**
     * @throws DiffkinException {@code wrong_type} for a null or empty name, {@code out_of_range}
     *                          for a negative link, {@code wrong_shape}, {@code non_finite} or
     *                          {@code not_rigid} for {@code T_link_frame}
     */
    public NamedFrame {
        if (name == null || name.isEmpty()) {
            throw new DiffkinException("wrong_type", "name: expected a frame name, got " + Names.quote(name));
        }
        if (link < 0) {
            throw new DiffkinException(
                    "out_of_range", "frame " + Names.quote(name) + " link: expected a link index >= 0, got " + link);
        }
        Validation.rigid(T_link_frame, "frame " + Names.quote(name) + " T_link_frame");
        T_link_frame = T_link_frame.clone();
    }

    /** @return a new {@code double[16]}, the transform from the link's frame to this frame */
    @Override
    public double[] T_link_frame() {
        return T_link_frame.clone();
    }

    /** @return this frame as a frame on its link */
    public FrameOnLink frame() {
        return new FrameOnLink(link, T_link_frame);
    }

    /** The transform itself, not to be written. */
    double[] transform() {
        return T_link_frame;
    }

    @Override
    public boolean equals(Object other) {
        return other instanceof NamedFrame f
                && f.name.equals(name)
                && f.link == link
                && Arrays.equals(f.T_link_frame, T_link_frame);
    }

    @Override
    public int hashCode() {
        return 31 * (31 * name.hashCode() + link) + Arrays.hashCode(T_link_frame);
    }

    @Override
    public String toString() {
        return "NamedFrame[name=" + name + ", link=" + link + ", T_link_frame=" + Arrays.toString(T_link_frame) + "]";
    }
}
