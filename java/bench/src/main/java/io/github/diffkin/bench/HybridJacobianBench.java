package io.github.diffkin.bench;

import io.github.diffkin.DHConvention;
import io.github.diffkin.DHJoint;
import io.github.diffkin.Frame;
import io.github.diffkin.Order;
import io.github.diffkin.Robot;
import io.github.diffkin.Workspace;
import java.util.List;
import java.util.concurrent.TimeUnit;
import org.openjdk.jmh.annotations.Benchmark;
import org.openjdk.jmh.annotations.BenchmarkMode;
import org.openjdk.jmh.annotations.Fork;
import org.openjdk.jmh.annotations.Measurement;
import org.openjdk.jmh.annotations.Mode;
import org.openjdk.jmh.annotations.OutputTimeUnit;
import org.openjdk.jmh.annotations.Scope;
import org.openjdk.jmh.annotations.Setup;
import org.openjdk.jmh.annotations.State;
import org.openjdk.jmh.annotations.Warmup;

/**
 * One hybrid Jacobian of the UR5 (standard DH) with a reused workspace and output array;
 * run with {@code -prof gc} to see the allocation per call (gc.alloc.rate.norm, B/op).
 */
@State(Scope.Thread)
@BenchmarkMode(Mode.AverageTime)
@OutputTimeUnit(TimeUnit.NANOSECONDS)
@Warmup(iterations = 3, time = 1)
@Measurement(iterations = 5, time = 1)
@Fork(1)
public class HybridJacobianBench {
    private static final double HALF_PI = Math.PI / 2;

    private Robot ur5;
    private Workspace ws;
    private double[] q;
    private double[] J_hybrid;

    /** UR5 standard DH: d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823. */
    @Setup
    public void setUp() {
        ur5 = Robot.fromDh(
                List.of(
                        DHJoint.revolute(0, HALF_PI, 0.089159, 0),
                        DHJoint.revolute(-0.425, 0, 0, 0),
                        DHJoint.revolute(-0.39225, 0, 0, 0),
                        DHJoint.revolute(0, HALF_PI, 0.10915, 0),
                        DHJoint.revolute(0, -HALF_PI, 0.09465, 0),
                        DHJoint.revolute(0, 0, 0.0823, 0)),
                DHConvention.STANDARD,
                null,
                null);
        ws = ur5.newWorkspace();
        q = new double[] {0.1, -1.2, 1.4, -0.3, 0.8, 0.5};
        J_hybrid = new double[6 * ur5.dof()];
    }

    @Benchmark
    public double[] hybridJacobian() {
        return ur5.jacobian(q, Frame.HYBRID, Order.WV, ws, J_hybrid);
    }
}
