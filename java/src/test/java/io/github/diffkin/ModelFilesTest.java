package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;
import static org.junit.jupiter.api.Assumptions.assumeTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.TestFactory;
import org.junit.jupiter.api.io.TempDir;

/**
 * Every built-in model of models/ loads, by path and by name (from the class path, where the
 * build puts models/), and its PoE descriptions agree with it; another folder of built-in
 * models can be chosen.
 */
class ModelFilesTest {
    private static final Path MODELS = Fixtures.repo().resolve("models");

    @TestFactory
    Stream<DynamicTest> modelsLoad() throws IOException {
        List<Path> files;
        try (Stream<Path> paths = Files.list(MODELS)) {
            files = paths.filter(p -> p.toString().endsWith(".json")).sorted().toList();
        }
        assertFalse(files.isEmpty(), "no model files in " + MODELS);
        return files.stream()
                .map(file -> DynamicTest.dynamicTest(file.getFileName().toString(), () -> {
                    Robot robot = ModelLoader.load(file);
                    assertTrue(robot.dof() > 0);
                    double[] q = new double[robot.dof()];
                    for (int i = 0; i < q.length; i++) {
                        q[i] = 0.3 + 0.1 * i;
                    }
                    for (PoeForm form : PoeForm.values()) {
                        KinematicsProperties.assertSameKinematics(robot, robot.toPoe(form), q, 1e-9);
                    }
                }));
    }

    @Test
    void builtInModelsLoadByName() throws IOException {
        List<String> names;
        try (Stream<Path> paths = Files.list(MODELS)) {
            names = paths.map(p -> p.getFileName().toString())
                    .filter(f -> f.endsWith(".json"))
                    .map(f -> f.substring(0, f.length() - 5))
                    .sorted()
                    .toList();
        }
        assumeTrue(System.getenv(ModelLoader.MODELS_DIR_ENV) == null, "DIFFKIN_MODELS_DIR chooses another folder");
        assertTrue(ModelLoader.modelsDir().isEmpty(), "the models come from the class path");
        assertEquals(names, ModelLoader.models(), "the class path's index lists the repository's models/");
        for (String name : names) {
            Robot byName = ModelLoader.load(name);
            KinematicsProperties.assertSameKinematics(
                    ModelLoader.load(MODELS.resolve(name + ".json")), byName, new double[byName.dof()], 0);
        }
        DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.load("nosuch"));
        assertEquals("io_error", e.code());
        assertTrue(
                e.getMessage()
                        .startsWith(
                                "nosuch: no such file or built-in model; built-in models: " + String.join(", ", names)),
                e.getMessage());
        assertEquals(
                "io_error",
                assertThrows(DiffkinException.class, () -> ModelLoader.load("puma560.json"))
                        .code(),
                "a name with an extension is a file");
        assertEquals(
                "io_error",
                assertThrows(DiffkinException.class, () -> ModelLoader.load("sub/puma560"))
                        .code(),
                "a name with a folder is a file");
    }

    @Test
    void theModelsFolderComesFromTheSystemProperty(@TempDir Path dir) throws IOException {
        Files.copy(MODELS.resolve("planar2r.json"), dir.resolve("mine.json"));
        Files.writeString(dir.resolve("notes.txt"), "not a model");
        System.setProperty(ModelLoader.MODELS_DIR_PROPERTY, dir.toString());
        try {
            assertEquals(List.of("mine"), ModelLoader.models());
            assertEquals(2, ModelLoader.load("mine").dof());
            assertEquals(
                    "io_error",
                    assertThrows(DiffkinException.class, () -> ModelLoader.load("puma560"))
                            .code());
        } finally {
            System.clearProperty(ModelLoader.MODELS_DIR_PROPERTY);
        }
    }
}
