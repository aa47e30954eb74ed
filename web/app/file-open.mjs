// Opening a local clip file: the Open button, the file input and a drop anywhere on the page.
// The files opened are kept by name, so that an undo can show one of them again.

/** open(file): shows a picked or dropped File. Returns { file(name) → File | undefined }. */
export function attachFileOpen({ button, input, overlay, open }) {
  const files = new Map();
  const pick = (file) => {
    if (!file) return;
    files.set(file.name, file);
    open(file);
  };
  button.addEventListener('click', () => input.click());
  input.addEventListener('change', () => {
    pick(input.files[0]);
    input.value = ''; // choosing the same file again is a change too
  });
  window.addEventListener('dragover', (e) => {
    e.preventDefault();
    overlay.hidden = false;
  });
  window.addEventListener('dragleave', (e) => e.relatedTarget === null && (overlay.hidden = true));
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    overlay.hidden = true;
    pick(e.dataTransfer?.files?.[0]);
  });
  return { file: (name) => files.get(name) };
}
