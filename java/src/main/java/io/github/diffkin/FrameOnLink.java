package io.github.diffkin;

import java.util.Arrays;

/**
 * A frame fixed on a link of a robot (spec/CONVENTIONS.md, section 6.7): link {@code k} of
 * {@link Robot#frames} ({@code 0} the base, {@code 1..chainSize()} the links) and the rigid
 * transform {@code T_link_frame} from that link's frame to this one, so that
 * {@code T_w_f(q) = frames(q)[k] · T_link_frame}. A point {@code p} on link {@code k} is the
 * frame {@code (k, [[I, p], [0, 1]])}. {@link Robot#frame(String)} and its siblings make them
 * from names, points and transforms; {@link Robot#jacobians} takes a list of them.
 *
 * @param link         the link index, {@code 0..chainSize()} of the robot it is used with
 * @param T_link_frame row-major 4x4 {@code double[16]}, rigid; copied in and out
 */
public record FrameOnLink(int link, double[] T_link_frame) {
    /**
     * @throws DiffkinException {@code out_of_range} for a negative link; {@code wrong_shape},
     *                          {@code non_finite} or {@code not_rigid} for {@code T_link_frame},
     *                          naming the field and what came
     */
    public FrameOnLink {
        if (link < 0) {
            throw new DiffkinException("out_of_range", "link: expected a link index >= 0, got " + link);
        }
        Validation.rigid(T_link_frame, "T_link_frame");
        T_link_frame = T_link_frame.clone();
    }

    /**
     * @param link a link index, {@code >= 0}
     * @return the frame of link {@code link} itself ({@code T_link_frame = I})
     */
    public static FrameOnLink of(int link) {
        return new FrameOnLink(link, SE3.identity(new double[16]));
    }

    /** @return a new {@code double[16]}, the transform from the link's frame to this frame */
    @Override
    public double[] T_link_frame() {
        return T_link_frame.clone();
    }

    /** The transform itself, not to be written: for the allocation-free evaluation. */
    double[] transform() {
        return T_link_frame;
    }

    @Override
    public boolean equals(Object other) {
        return other instanceof FrameOnLink f && f.link == link && Arrays.equals(f.T_link_frame, T_link_frame);
    }

    @Override
    public int hashCode() {
        return 31 * link + Arrays.hashCode(T_link_frame);
    }

    @Override
    public String toString() {
        return "FrameOnLink[link=" + link + ", T_link_frame=" + Arrays.toString(T_link_frame) + "]";
    }
}
