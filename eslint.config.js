// Lint: typescript-eslint's recommended rules, plus the layer rules of docs/ARCHITECTURE.md
// ("The layers and their arrows", "The lint rules"). Each layer may import only the layers below it:
//   core ← view ← ui ← app;   lessons → core, and the app only through its widget entry;
//   ui/kit (DOM, formatting, plots, storage) imports only itself, and is all that the lessons take from src/ui;
//   build-time code (src/lessons/build) is imported only by the lessons' vite plugin, tests, bench and scripts.
// src/core imports nothing from three.js, the DOM or the other layers, so it runs in Node, a worker or the page alike.
import tseslint from 'typescript-eslint';

/** Build-time code (the lesson compiler) stays out of the page: only build/ itself and the build-time users import it. */
const noBuild = {
  group: ['**/build/**'],
  message: 'Only build-time code imports src/lessons/build (the vite plugin, tests, bench, scripts): the page must not (docs/ARCHITECTURE.md).',
};

/** No `..` after a folder name or `./` (`./../app`, `../core/../app`): it would walk around the prefixes a layer rule allows. */
const noDetour = { regex: '(^\\./|[^./]/)\\.\\.(/|$)', message: 'Write an import path without a `..` after a folder name or `./` (the layer rules read the path as written; docs/ARCHITECTURE.md).' };

/** The same layer rules for `import()`: a dynamic import of the app from the ui or the lessons (the widget entry is loaded by import.meta.glob). */
const noDynamicApp = ['error', {
  selector: 'ImportExpression > Literal[value=/(^|\\/)app\\//]',
  message: 'src/ui and src/lessons do not import the app, not even with import() (docs/ARCHITECTURE.md).',
}];

/**
 * The ui layer's rule for the files `files`: `refused` matches every import they may not make, `viewTypes`
 * the view modules (all but the palette) they may import types from only.
 */
function uiImports(files, refused, viewTypes) {
  return {
    files,
    rules: {
      '@typescript-eslint/no-restricted-imports': ['error', {
        patterns: [
          { regex: refused, message: 'src/ui imports only src/core, the view (src/view/palette.ts; other view modules for types only), stylesheets and itself; never src/app: a panel receives a PlaygroundModel (src/ui/model.ts; docs/ARCHITECTURE.md).' },
          { regex: viewTypes, allowTypeImports: true, message: 'src/ui imports from the view only its palette, and types (docs/ARCHITECTURE.md).' },
          noDetour,
        ],
      }],
      'no-restricted-syntax': noDynamicApp,
    },
  };
}

export default tseslint.config(
  { ignores: ['dist/**', 'node_modules/**', 'learn/**', 'test-results/**', 'playwright-report/**', 'bench/results/**'] },
  ...tseslint.configs.recommended,
  {
    rules: {
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_', varsIgnorePattern: '^_' }],
      '@typescript-eslint/no-non-null-assertion': 'off',
    },
  },
  {
    // Everything outside a build/ folder, except the build-time users, leaves build code alone.
    files: ['**/*.ts', '**/*.mts', '**/*.js', '**/*.mjs'],
    ignores: ['src/lessons/build/**', 'src/lessons/vitePlugin.ts', 'tests/**', 'bench/**', 'scripts/**', 'vite.config.ts', 'vitest.config.ts'],
    rules: {
      'no-restricted-imports': ['error', { patterns: [noBuild] }],
    },
  },
  {
    files: ['src/core/**/*.ts'],
    languageOptions: {
      globals: {},
    },
    rules: {
      'no-restricted-imports': ['error', {
        patterns: [
          { group: ['three', 'three/*'], message: 'src/core must not import three.js (docs/ARCHITECTURE.md: the core has no view).' },
          { group: ['**/view/**', '**/ui/**', '**/app/**', '**/lessons/**'], message: 'src/core must not import the view, UI, app or lesson layers.' },
        ],
      }],
      'no-restricted-globals': ['error',
        { name: 'window', message: 'src/core must not touch the DOM.' },
        { name: 'document', message: 'src/core must not touch the DOM.' },
        { name: 'localStorage', message: 'src/core must not touch browser storage.' },
        { name: 'navigator', message: 'src/core must not touch the browser.' },
        { name: 'HTMLElement', message: 'src/core must not touch the DOM.' },
        { name: 'requestAnimationFrame', message: 'src/core must not depend on the browser frame loop.' },
      ],
    },
  },
  {
    // The view draws the core's state with three.js: it imports only the core, three and itself.
    files: ['src/view/**/*.ts'],
    rules: {
      'no-restricted-imports': ['error', {
        patterns: [
          { regex: '^(?!three(/|$)|\\./|\\.\\./core/)', message: 'src/view imports only src/core, three.js and itself (docs/ARCHITECTURE.md).' },
          noDetour,
        ],
      }],
    },
  },
  {
    // The lessons reach the playground only through its widget entry (src/app/widget.ts, loaded lazily by
    // src/lessons/runtime/chainWidget.ts) and the widget's types (src/app/types.ts, type imports only);
    // from src/ui they take only the kit they share with the panels (src/ui/kit: DOM, formatting, plots, storage).
    files: ['src/lessons/**/*.ts'],
    rules: {
      '@typescript-eslint/no-restricted-imports': ['error', {
        patterns: [
          { group: ['**/app/*', '!**/app/widget', '!**/app/types'], message: 'src/lessons imports the app only through src/app/widget.ts (docs/ARCHITECTURE.md).' },
          { group: ['**/app/types'], allowTypeImports: true, message: 'src/lessons imports only types from src/app/types.ts (docs/ARCHITECTURE.md).' },
          { regex: '(^|/)ui/(?!kit/)', message: 'src/lessons imports from src/ui only its kit, src/ui/kit (docs/ARCHITECTURE.md).' },
          noDetour,
        ],
      }],
      'no-restricted-syntax': noDynamicApp,
    },
  },
  // The panels (src/ui) import only the core, the view's palette (and the view's other modules for their
  // types), stylesheets and src/ui itself; never the app: they receive a PlaygroundModel (src/ui/model.ts).
  uiImports(['src/ui/*.ts'], '^(?!\\./|\\.\\./(core|view)/|\\.\\./styles/[\\w-]+\\.css$)', '^\\.\\./view/(?!palette$)'),
  {
    // The kit (src/ui/kit: DOM, formatting, plots, storage) is shared by the panels and the lesson widgets,
    // so it imports only itself: a lesson page that uses it loads nothing of the playground.
    files: ['src/ui/kit/**/*.ts'],
    rules: {
      '@typescript-eslint/no-restricted-imports': ['error', {
        patterns: [{ regex: '^(?!\\./)', message: 'src/ui/kit imports only itself (the lessons share it; docs/ARCHITECTURE.md).' }, noDetour],
      }],
      'no-restricted-syntax': noDynamicApp,
    },
  },
);
